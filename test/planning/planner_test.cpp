// Contract suite: every planner kind on the same small maps, plus the quadtree planner's error
// paths and path shortening.

#include <chrono>
#include <cmath>
#include <memory>
#include <random>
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
  if (kind == PlannerKind::kQuadtree) return makeQuadtreePlanner(cs, kMinCell, true, true);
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
  // Every planner says "no path", at once: the sampling planners too, which could only time
  // out, since the start and the goal lie in separate parts of the free space.
  EXPECT_EQ(r.status, PlanStatus::kNoPath) << r.message;
  EXPECT_TRUE(r.points.empty());
  EXPECT_FALSE(r.message.empty());
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract,
                         ::testing::Values(PlannerKind::kQuadtree, PlannerKind::kRrtStar,
                                           PlannerKind::kPrm, PlannerKind::kBitStar),
                         [](const auto& param_info) { return plannerName(param_info.param); });

TEST(QuadtreePlanner, PathRunsThroughLeafCentresAndFreePixelsOfMixedCells) {
  const map::ConfigSpace cs = test::lCorridorMap();
  const Quadtree qt(cs.freeMask(), cs.grid().width(), cs.grid().height(), kMinCell);
  for (const bool pixels : {false, true}) {
    auto planner = makeQuadtreePlanner(cs, kMinCell, true, pixels);
    const LegResult r = planner->plan({0.6, 0.6}, {5.4, 5.4});
    ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
    for (std::size_t i = 1; i + 1 < r.points.size(); ++i) {
      const Eigen::Vector2d uv = cs.grid().worldToGrid(r.points[i]);
      const int c = static_cast<int>(uv.x());
      const int row = static_cast<int>(uv.y());
      const int leaf = qt.leafAt(c, row);
      ASSERT_GE(leaf, 0);
      const QuadLeaf& f = qt.leaves()[static_cast<std::size_t>(leaf)];
      if (f.free) {
        EXPECT_LT((qt.centerGrid(leaf) - uv).norm(), 1e-9);
      } else {
        // Only through the free pixels of a mixed minimum cell, at their centres.
        EXPECT_TRUE(pixels);
        EXPECT_EQ(f.size, kMinCell);
        EXPECT_TRUE(cs.isFree(c, row));
        EXPECT_LT((Eigen::Vector2d(c + 0.5, row + 0.5) - uv).norm(), 1e-9);
      }
    }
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

TEST(OmplPlanner, AnytimePlannersStopAtTheLimitOnceTheyHaveAPath) {
  // The limit is the time to improve a path; only a search without one goes on, up to 10 times
  // the limit. RRT* and BIT* add their path to OMPL's problem definition only when they return,
  // and every leg ran for the whole 10 times (p3plan --planner rrtstar: 10 s a leg at 1 s).
  const map::ConfigSpace cs = test::lCorridorMap();
  constexpr double kLimit = 0.2;  // s; giving up would take 2 s
  for (const PlannerKind kind : {PlannerKind::kRrtStar, PlannerKind::kBitStar}) {
    auto planner = makeOmplPlanner(cs, kind, kLimit, 7);
    const auto t0 = std::chrono::steady_clock::now();
    const LegResult r = planner->plan({0.6, 0.6}, {5.4, 5.4});
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.status, PlanStatus::kOk) << plannerName(kind) << ": " << r.message;
    EXPECT_LT(elapsed_s, 6 * kLimit) << plannerName(kind);
  }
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
  const LegResult r = makeQuadtreePlanner(cs, 10, true, true)->plan({1.0, 1.0}, {5.0, 3.0});
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_NE(r.message.find("also through its free pixels"), std::string::npos) << r.message;
  // The centroid method, and the pixels above MixedCells' largest cell: refined by halving.
  for (const bool pixels : {false, true}) {
    const LegResult big =
        makeQuadtreePlanner(cs, pixels ? 20 : 10, true, pixels)->plan({1.0, 1.0}, {5.0, 3.0});
    EXPECT_EQ(big.status, PlanStatus::kNoPath);
    EXPECT_NE(big.message.find("down to 1 px"), std::string::npos) << big.message;
  }
}

TEST(QuadtreeRefinement, LargeCellsAreHalvedForANarrowDoor) {
  const map::ConfigSpace cs = narrowOffGridDoor();
  const LegResult r = makeQuadtreePlanner(cs, 20, true, true)->plan({1.0, 1.0}, {5.0, 3.0});
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_GT(r.refined_min_cell_px, 0);
  EXPECT_LT(r.refined_min_cell_px, 20);
}

// With the free pixels of the mixed minimum cells, the planner finds a path exactly when the
// free mask joins the two points (4-connected pixels), whatever the cell size, and every
// segment of it is free: random rooms with gaps of every width.
TEST(QuadtreeMixedCells, PathExactlyWhenTheFreePixelsJoin) {
  int planned = 0;
  int apart = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    map::OccupancyGrid g = test::freeGrid(90 + static_cast<int>(seed) * 11, 70);
    std::uniform_real_distribution<double> ux(0.0, g.width() * 0.05);
    std::uniform_real_distribution<double> uy(0.0, g.height() * 0.05);
    std::uniform_real_distribution<double> ext(0.1, 1.5);
    for (int b = 0; b < 14; ++b) {
      const double x = ux(rng);
      const double y = uy(rng);
      test::fillRect(g, x, y, x + ext(rng), y + ext(rng));
    }
    const map::ConfigSpace cs(std::move(g), map::ConfigSpaceParams{0.15, 0.0});
    const int w = cs.grid().width();
    const int h = cs.grid().height();
    const std::vector<std::uint8_t>& mask = cs.freeMask();
    // 4-connected components of the free pixels.
    std::vector<int> comp(mask.size(), -1);
    std::vector<int> free_px;
    for (int s = 0; s < w * h; ++s) {
      if (!mask[static_cast<std::size_t>(s)]) continue;
      free_px.push_back(s);
      if (comp[static_cast<std::size_t>(s)] >= 0) continue;
      std::vector<int> stack{s};
      comp[static_cast<std::size_t>(s)] = s;
      while (!stack.empty()) {
        const int u = stack.back();
        stack.pop_back();
        const int x = u % w;
        const int y = u / w;
        for (const int v : {x > 0 ? u - 1 : -1, x + 1 < w ? u + 1 : -1, y > 0 ? u - w : -1,
                            y + 1 < h ? u + w : -1}) {
          if (v < 0 || !mask[static_cast<std::size_t>(v)] || comp[static_cast<std::size_t>(v)] >= 0)
            continue;
          comp[static_cast<std::size_t>(v)] = s;
          stack.push_back(v);
        }
      }
    }
    ASSERT_GT(free_px.size(), 100u);
    std::uniform_int_distribution<std::size_t> pick(0, free_px.size() - 1);
    for (const int cell : {3, 7, 10, 16}) {
      auto planner = makeQuadtreePlanner(cs, cell, true, true);
      for (int trial = 0; trial < 12; ++trial) {
        const int a = free_px[pick(rng)];
        const int b = free_px[pick(rng)];
        const Eigen::Vector2d pa = cs.grid().cellCenter(a % w, a / w);
        const Eigen::Vector2d pb = cs.grid().cellCenter(b % w, b / w);
        const LegResult r = planner->plan(pa, pb);
        if (comp[static_cast<std::size_t>(a)] != comp[static_cast<std::size_t>(b)]) {
          EXPECT_EQ(r.status, PlanStatus::kNoPath) << "seed " << seed << " cell " << cell;
          ++apart;
          continue;
        }
        expectValidPath(cs, r, pa, pb);
        ++planned;
      }
    }
  }
  EXPECT_GT(planned, 100);
  EXPECT_GT(apart, 10);
}

// A corridor at 45 degrees whose free band holds 10-px cells that touch only at their corners:
// the original method finds no way along it, the free pixels of the cells between do, and the
// path found is nearly straight.
TEST(QuadtreeMixedCells, DiagonalCorridorOfCellsTouchingAtCorners) {
  map::OccupancyGrid g = test::freeGrid(200, 200);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 200; ++c) {
      if (std::abs(c - r) > 20) g.set(c, r, map::CellState::kOccupied);
    }
  }
  const map::ConfigSpace cs(std::move(g), map::ConfigSpaceParams{});
  const Eigen::Vector2d a = cs.grid().cellCenter(30, 30);
  const Eigen::Vector2d b = cs.grid().cellCenter(170, 170);
  EXPECT_EQ(makeQuadtreePlanner(cs, 10, false)->plan(a, b).status, PlanStatus::kNoPath);
  const LegResult r = makeQuadtreePlanner(cs, 10, true, true)->plan(a, b);
  expectValidPath(cs, r, a, b);
  EXPECT_EQ(r.refined_min_cell_px, 1);
  EXPECT_LT(length(shortenPathDense(cs, r.points)), 1.01 * (b - a).norm());
}

}  // namespace
}  // namespace p3dx::planning
