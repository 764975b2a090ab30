// Contract suite: every planner kind on the same small maps, plus the quadtree planner's error
// paths and path shortening.

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "p3dx/planning/path_planner.hpp"
#include "p3dx/planning/quadtree.hpp"
#include "p3dx/planning/shortening.hpp"
#include "test_maps.hpp"

namespace p3dx::planning {
namespace {

// The test maps' passages leave 0.3-0.6 m of free configuration space: narrower than a
// 10-px (0.5 m) minimum cell can reliably tile, so the quadtree uses 2-px cells here.
constexpr int kMinCell = 2;
constexpr double kOmplTime = 0.3;  // s

std::unique_ptr<PathPlanner> make(const map::ConfigSpace& cs, PlannerKind kind) {
  if (kind == PlannerKind::kQuadtree) return makeQuadtreePlanner(cs, kMinCell);
  return makeOmplPlanner(cs, kind, kOmplTime, 42);
}

double length(const std::vector<Eigen::Vector2d>& p) {
  double l = 0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

void expectValidPath(const map::ConfigSpace& cs, const LegResult& r, const Eigen::Vector2d& a,
                     const Eigen::Vector2d& b) {
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  ASSERT_GE(r.points.size(), 2u);
  EXPECT_EQ(r.points.front(), a);  // exact, not approximately
  EXPECT_EQ(r.points.back(), b);
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    EXPECT_TRUE(cs.segmentFree(r.points[i - 1], r.points[i]))
        << "segment " << i << " (" << r.points[i - 1].transpose() << ") -> ("
        << r.points[i].transpose() << ")";
  }
}

class PlannerContract : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(PlannerContract, ThroughADoor) {
  const map::ConfigSpace cs = test::doorMap(0.9);
  auto planner = make(cs, GetParam());
  const Eigen::Vector2d a(1.0, 1.0), b(5.0, 3.0);
  const LegResult r = planner->plan(a, b);
  expectValidPath(cs, r, a, b);
  // It must go through the door (around x = 3, y in the gap).
  bool crossed = false;
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    const Eigen::Vector2d p = r.points[i - 1], q = r.points[i];
    if ((p.x() - 3.0) * (q.x() - 3.0) <= 0 && p.x() != q.x()) {
      const double y = p.y() + (q.y() - p.y()) * (3.0 - p.x()) / (q.x() - p.x());
      EXPECT_NEAR(y, 2.0, 0.45);
      crossed = true;
    }
  }
  EXPECT_TRUE(crossed);
  // Shortening keeps it valid and no longer.
  const std::vector<Eigen::Vector2d> s = shortenPath(cs, r.points);
  LegResult rs = r;
  rs.points = s;
  expectValidPath(cs, rs, a, b);
  EXPECT_LE(length(s), length(r.points) + 1e-9);
}

TEST_P(PlannerContract, AlongAnLCorridor) {
  const map::ConfigSpace cs = test::lCorridorMap();
  auto planner = make(cs, GetParam());
  const Eigen::Vector2d a(0.6, 0.6), b(5.4, 5.4);
  // Two legs with the same planner object (re-use must work).
  for (int leg = 0; leg < 2; ++leg) {
    const LegResult r = leg == 0 ? planner->plan(a, b) : planner->plan(b, a);
    expectValidPath(cs, r, leg == 0 ? a : b, leg == 0 ? b : a);
    // The corridor forces a detour (the straight line is 6.8 m; cutting the inner corner
    // as closely as the inflation allows gives about 8.9 m).
    EXPECT_GT(length(r.points), 8.5);
  }
}

TEST_P(PlannerContract, InvalidWaypointsAreReported) {
  const map::ConfigSpace cs = test::doorMap(0.9);
  auto planner = make(cs, GetParam());
  const LegResult in_wall = planner->plan({3.0, 0.5}, {5.0, 3.0});
  EXPECT_EQ(in_wall.status, PlanStatus::kStartInvalid);
  EXPECT_NE(in_wall.message.find("start (3.00, 0.50)"), std::string::npos) << in_wall.message;
  EXPECT_NE(in_wall.message.find("obstacle"), std::string::npos) << in_wall.message;
  // 0.2 m from the wall face: clearance ~0.2 m < 0.3 m inflation.
  const LegResult near = planner->plan({1.0, 1.0}, {3.3, 1.0});
  EXPECT_EQ(near.status, PlanStatus::kGoalInvalid);
  EXPECT_NE(near.message.find("from free space"), std::string::npos) << near.message;
  const LegResult outside = planner->plan({1.0, 1.0}, {7.0, 1.0});
  EXPECT_EQ(outside.status, PlanStatus::kGoalInvalid);
  EXPECT_NE(outside.message.find("outside the map"), std::string::npos) << outside.message;
}

TEST_P(PlannerContract, DisconnectedMapFails) {
  const map::ConfigSpace cs = test::disconnectedMap();
  auto planner = make(cs, GetParam());
  const LegResult r = planner->plan({1.0, 1.0}, {5.0, 3.0});
  EXPECT_TRUE(r.status == PlanStatus::kNoPath || r.status == PlanStatus::kTimeout)
      << static_cast<int>(r.status);
  EXPECT_TRUE(r.points.empty());
  EXPECT_FALSE(r.message.empty());
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract,
                         ::testing::Values(PlannerKind::kQuadtree, PlannerKind::kRrtStar,
                                           PlannerKind::kPrm, PlannerKind::kBitStar),
                         [](const auto& param_info) { return plannerName(param_info.param); });

TEST(QuadtreePlanner, PathRunsThroughLeafCentres) {
  const map::ConfigSpace cs = test::lCorridorMap();
  const Quadtree qt(cs.freeMask(), cs.grid().width(), cs.grid().height(), kMinCell);
  auto planner = makeQuadtreePlanner(cs, kMinCell);
  const LegResult r = planner->plan({0.6, 0.6}, {5.4, 5.4});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  for (std::size_t i = 1; i + 1 < r.points.size(); ++i) {
    const Eigen::Vector2d uv = cs.grid().worldToGrid(r.points[i]);
    const int leaf = qt.leafAt(static_cast<int>(uv.x()), static_cast<int>(uv.y()));
    ASSERT_GE(leaf, 0);
    EXPECT_TRUE(qt.leaves()[static_cast<std::size_t>(leaf)].free);
    EXPECT_LT((qt.centerGrid(leaf) - uv).norm(), 1e-9);
  }
}

TEST(QuadtreePlanner, SameLeafIsADirectSegment) {
  const map::ConfigSpace cs = test::doorMap();
  const Quadtree qt(cs.freeMask(), cs.grid().width(), cs.grid().height(), 10);
  int biggest = 0;
  for (int i = 0; i < qt.leafCount(); ++i) {
    const QuadLeaf& f = qt.leaves()[static_cast<std::size_t>(i)];
    if (f.free && f.size > qt.leaves()[static_cast<std::size_t>(biggest)].size) biggest = i;
  }
  const QuadLeaf& f = qt.leaves()[static_cast<std::size_t>(biggest)];
  ASSERT_TRUE(f.free);
  ASSERT_GE(f.size, 20);
  const Eigen::Vector2d a = cs.grid().gridToWorld({f.col + 1.5, f.row + 1.5});
  const Eigen::Vector2d b = cs.grid().gridToWorld({f.col + f.size - 1.5, f.row + f.size - 1.5});
  auto planner = makeQuadtreePlanner(cs, 10);
  const LegResult r = planner->plan(a, b);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_EQ(r.points, (std::vector<Eigen::Vector2d>{a, b}));
}

TEST(QuadtreePlanner, FreeWaypointInABlockedCellIsConnectedToANearbyFreeCell) {
  const map::ConfigSpace cs = test::doorMap(0.9);
  const map::OccupancyGrid& g = cs.grid();
  const Quadtree qt(cs.freeMask(), g.width(), g.height(), 10);
  auto planner = makeQuadtreePlanner(cs, 10);
  int tried = 0;
  for (int r = 0; r < g.height(); r += 3) {
    for (int c = 0; c < g.width() / 2; c += 3) {  // left room
      if (!cs.isFree(c, r) || qt.leaves()[static_cast<std::size_t>(qt.leafAt(c, r))].free) {
        continue;
      }
      const Eigen::Vector2d a = g.cellCenter(c, r), b(1.5, 2.0);
      const LegResult res = planner->plan(a, b);
      expectValidPath(cs, res, a, b);
      ++tried;
    }
  }
  EXPECT_GT(tried, 10);
}

TEST(QuadtreePlanner, OriginalMethodFindsNoPathThroughADoorNarrowerThanTheMinimumCell) {
  // 0.9 m door - 2 x 0.3 m inflation = 0.3 m of free space: no 10-px (0.5 m) cell fits.
  const map::ConfigSpace cs = test::doorMap(0.9);
  auto planner = makeQuadtreePlanner(cs, 10, /*refine_narrow=*/false);
  const LegResult r = planner->plan({1.0, 1.0}, {5.0, 3.0});
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_NE(r.message.find("minimum cell of 10 px"), std::string::npos) << r.message;
}

TEST(QuadtreePlanner, RejectsBadMinimumCell) {
  const map::ConfigSpace cs = test::doorMap();
  EXPECT_THROW(makeQuadtreePlanner(cs, 0), std::invalid_argument);
}

TEST(OmplPlanner, RejectsBadArguments) {
  const map::ConfigSpace cs = test::doorMap();
  EXPECT_THROW(makeOmplPlanner(cs, PlannerKind::kQuadtree, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(makeOmplPlanner(cs, PlannerKind::kRrtStar, 0.0, 1), std::invalid_argument);
}

TEST(ShortenPath, KeepsEndpointsAndFreeSegments) {
  const map::ConfigSpace cs = test::lCorridorMap();
  auto planner = makeQuadtreePlanner(cs, kMinCell);
  const LegResult r = planner->plan({0.6, 0.6}, {5.4, 5.4});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  const std::vector<Eigen::Vector2d> s = shortenPath(cs, r.points);
  ASSERT_GE(s.size(), 3u);  // the corner cannot be cut
  EXPECT_LT(s.size(), r.points.size());
  EXPECT_EQ(s.front(), r.points.front());
  EXPECT_EQ(s.back(), r.points.back());
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_TRUE(cs.segmentFree(s[i - 1], s[i]));
  // A subsequence of the input.
  std::size_t j = 0;
  for (const Eigen::Vector2d& p : s) {
    while (j < r.points.size() && r.points[j] != p) ++j;
    ASSERT_LT(j, r.points.size()) << "point not from the input";
  }
  EXPECT_LT(length(s), length(r.points));
}

TEST(ShortenPath, VisibleEndsGiveOneSegmentAndShortInputsAreKept) {
  const map::ConfigSpace cs = test::doorMap();
  const std::vector<Eigen::Vector2d> p = {{0.5, 0.5}, {1.5, 2.5}, {2.0, 0.6}, {2.5, 0.5}};
  const std::vector<Eigen::Vector2d> s = shortenPath(cs, p);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.front(), p.front());
  EXPECT_EQ(s.back(), p.back());
  const std::vector<Eigen::Vector2d> two = {{0.5, 0.5}, {5.0, 3.0}};
  EXPECT_EQ(shortenPath(cs, two), two);  // kept even though it crosses the wall
  EXPECT_TRUE(shortenPath(cs, {}).empty());
}

TEST(DensifyPath, InsertsEvenlySpacedPointsAndKeepsTheOriginals) {
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {1, 0}, {1, 0.25}};
  const std::vector<Eigen::Vector2d> d = densifyPath(p, 0.3);
  // 1 m -> 4 pieces of 0.25 m; 0.25 m -> 1 piece.
  ASSERT_EQ(d.size(), 6u);
  EXPECT_EQ(d[0], p[0]);
  EXPECT_EQ(d[4], p[1]);
  EXPECT_EQ(d[5], p[2]);
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LE((d[i] - d[i - 1]).norm(), 0.3 + 1e-12);
  EXPECT_NEAR((d[1] - d[0]).norm(), 0.25, 1e-12);
  EXPECT_THROW(densifyPath(p, 0.0), std::invalid_argument);
  EXPECT_TRUE(densifyPath({}, 0.1).empty());
}

TEST(ShortenPathDense, CutsTheCornerTheCentroidPathCannot) {
  const map::ConfigSpace cs = test::lCorridorMap();
  const LegResult r = makeQuadtreePlanner(cs, kMinCell)->plan({0.6, 0.6}, {5.4, 5.4});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  const std::vector<Eigen::Vector2d> greedy = shortenPath(cs, r.points);
  const std::vector<Eigen::Vector2d> dense = shortenPathDense(cs, r.points, 0.1);
  EXPECT_EQ(dense.front(), r.points.front());
  EXPECT_EQ(dense.back(), r.points.back());
  for (std::size_t i = 1; i < dense.size(); ++i)
    EXPECT_TRUE(cs.segmentFree(dense[i - 1], dense[i]));
  EXPECT_LE(length(dense), length(greedy) + 1e-9);
  // Close to the taut path hugging the inflated inner corner (about 8.9 m, see above).
  EXPECT_LT(length(dense), 9.1);
}

}  // namespace
}  // namespace p3dx::planning

namespace p3dx::planning {
namespace {

// A 0.8 m door off the 10 px cell grid leaves 4-5 px of free configuration space: too narrow
// for any 10 px leaf, so only the refinement passes it.
map::ConfigSpace narrowOffGridDoor() {
  map::OccupancyGrid g = test::freeGrid(120, 80);
  test::fillRect(g, 2.9, 0.0, 3.1, 2.23 - 0.4);
  test::fillRect(g, 2.9, 2.23 + 0.4, 3.1, 4.0);
  return map::ConfigSpace(std::move(g), map::ConfigSpaceParams{});
}

TEST(QuadtreeRefinement, NarrowDoorNeedsFinerCells) {
  const map::ConfigSpace cs = narrowOffGridDoor();
  const Eigen::Vector2d a(1.0, 1.0), b(5.0, 3.0);
  const LegResult original = makeQuadtreePlanner(cs, 10, false)->plan(a, b);
  EXPECT_EQ(original.status, PlanStatus::kNoPath);
  const LegResult refined = makeQuadtreePlanner(cs, 10, true)->plan(a, b);
  ASSERT_EQ(refined.status, PlanStatus::kOk) << refined.message;
  EXPECT_GT(refined.refined_min_cell_px, 0);
  EXPECT_LT(refined.refined_min_cell_px, 10);
  for (std::size_t i = 1; i < refined.points.size(); ++i) {
    EXPECT_TRUE(cs.segmentFree(refined.points[i - 1], refined.points[i]));
  }
}

TEST(QuadtreeRefinement, DisconnectedStaysNoPath) {
  const map::ConfigSpace cs = test::disconnectedMap();
  const LegResult r = makeQuadtreePlanner(cs, 10, true)->plan({1.0, 1.0}, {5.0, 3.0});
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_NE(r.message.find("down to 1 px"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace p3dx::planning
