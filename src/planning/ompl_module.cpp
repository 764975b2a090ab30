// The OMPL search (ompl_search.hpp), the only code built into libp3dx_planning_ompl.so: OMPL's
// RRT*, PRM and BIT* over the map's bounding box with the validity test given.

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_search.hpp"

namespace p3dx::planning::ompl_module {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// How often (s) a second thread evaluates the time budget, so that the planners' loops only
// read a flag.
constexpr double kBudgetCheckPeriodS = 0.005;

std::vector<Eigen::Vector2d> toPoints(const og::PathGeometric& path) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(path.getStateCount());
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const auto* s = path.getState(i)->as<ob::RealVectorStateSpace::StateType>();
    out.emplace_back(s->values[0], s->values[1]);
  }
  return out;
}

// Sets OMPL's (process-wide) console level for a scope; OMPL's informational output would
// flood the diagnostics on stderr.
class ScopedOmplLogLevel {
 public:
  explicit ScopedOmplLogLevel(ompl::msg::LogLevel level) : saved_(ompl::msg::getLogLevel()) {
    ompl::msg::setLogLevel(level);
  }
  ~ScopedOmplLogLevel() { ompl::msg::setLogLevel(saved_); }
  ScopedOmplLogLevel(const ScopedOmplLogLevel&) = delete;
  ScopedOmplLogLevel& operator=(const ScopedOmplLogLevel&) = delete;

 private:
  ompl::msg::LogLevel saved_;
};

class OmplSearch final : public Search {
 public:
  explicit OmplSearch(const SearchSpace& space) : valid_(space.valid) {
    auto state_space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, space.lo.x());
    bounds.setLow(1, space.lo.y());
    bounds.setHigh(0, space.hi.x());
    bounds.setHigh(1, space.hi.y());
    state_space->setBounds(bounds);
    state_space->setLongestValidSegmentFraction(space.check_resolution_m /
                                                state_space->getMaximumExtent());
    setup_ = std::make_unique<og::SimpleSetup>(state_space);
    const auto* valid = &valid_;
    setup_->setStateValidityChecker([valid](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      return (*valid)(Eigen::Vector2d(v->values[0], v->values[1]));
    });
    const ob::SpaceInformationPtr& si = setup_->getSpaceInformation();
    switch (space.algorithm) {
      case Algorithm::kRrtStar:
        setup_->setPlanner(std::make_shared<og::RRTstar>(si));
        break;
      case Algorithm::kPrm:
        setup_->setPlanner(std::make_shared<og::PRM>(si));
        break;
      case Algorithm::kBitStar:
        setup_->setPlanner(std::make_shared<og::BITstar>(si));
        break;
    }
    setup_->setup();
  }

  SearchResult solve(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double time_limit_s,
                     double give_up_factor, const std::atomic<bool>* cancel) override {
    SearchResult r;
    const ScopedOmplLogLevel quiet(ompl::msg::LOG_ERROR);
    setup_->clear();
    ob::ScopedState<> s(setup_->getStateSpace());
    ob::ScopedState<> g(setup_->getStateSpace());
    s[0] = start.x();
    s[1] = start.y();
    g[0] = goal.x();
    g[1] = goal.y();
    setup_->setStartAndGoalStates(s, g);
    // The planners poll the condition in their loops (every iteration), so a raised flag
    // ends the search within one iteration. The time limit is the budget for improving a
    // path (these planners are anytime); a search that has no path yet goes on up to
    // give_up_factor times the limit, so that a loaded machine (fewer iterations per second)
    // still finds the path an idle one finds, only later.
    // RRT* and BIT* add their path to the problem definition only when they return, so
    // hasExactSolution() alone stayed false until the give-up time: every RRT* leg ran 10 times
    // its limit (p3plan --planner rrtstar, 1 s per leg: 10 s a leg). Their intermediate
    // solutions say a path exists as soon as they find one; PRM adds its path when found.
    const ob::ProblemDefinitionPtr& pdef = setup_->getProblemDefinition();
    auto found = std::make_shared<std::atomic<bool>>(false);
    pdef->setIntermediateSolutionCallback(
        [found](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
          found->store(true, std::memory_order_relaxed);
        });
    const double limit_s = time_limit_s;
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerTerminationCondition budget(
        [pdef, found, limit_s, give_up_factor, t0] {
          const double elapsed_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (elapsed_s < limit_s) return false;
          return found->load(std::memory_order_relaxed) || pdef->hasExactSolution() ||
                 elapsed_s >= give_up_factor * limit_s;
        },
        kBudgetCheckPeriodS);
    const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
        budget, ob::PlannerTerminationCondition([cancel] {
          return cancel != nullptr && cancel->load(std::memory_order_relaxed);
        }));
    const ob::PlannerStatus status = setup_->solve(ptc);
    r.status = status.asString();
    if (cancel != nullptr && cancel->load()) {
      r.outcome = Outcome::kCancelled;
      return r;
    }
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      r.outcome =
          status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
              ? Outcome::kTimeout
              : Outcome::kNoPath;
      return r;
    }
    r.outcome = Outcome::kExact;
    r.unsimplified = toPoints(setup_->getSolutionPath());
    setup_->simplifySolution();
    og::PathGeometric& path = setup_->getSolutionPath();
    const double length = path.length();
    path.interpolate(static_cast<unsigned>(std::ceil(length / kMaxPointSpacing)) + 1);
    r.simplified = toPoints(path);
    return r;
  }

 private:
  std::function<bool(const Eigen::Vector2d&)> valid_;
  std::unique_ptr<og::SimpleSetup> setup_;
};

}  // namespace
}  // namespace p3dx::planning::ompl_module

extern "C" __attribute__((visibility("default"))) p3dx::planning::ompl_module::Search*
p3dx_ompl_create_search(const p3dx::planning::ompl_module::SearchSpace& space, unsigned seed) {
  namespace om = p3dx::planning::ompl_module;
  {
    // OMPL's seed is process-wide and takes effect only before OMPL's first random generator is
    // created (later calls are ignored, with an error message we silence).
    const om::ScopedOmplLogLevel quiet(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
  }
  const om::ScopedOmplLogLevel quiet(ompl::msg::LOG_ERROR);
  return new om::OmplSearch(space);
}
