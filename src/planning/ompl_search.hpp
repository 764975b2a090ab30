#pragma once
// The OMPL search behind makeOmplPlanner, built as a module (libp3dx_planning_ompl.so,
// p3dx/io/module.hpp) that makeOmplPlanner loads on first use: OMPL and what it links (ODE,
// Boost, LAPACK, X11) cost every process about 6 ms of dynamic linking at start, and most runs
// never ask for a sampling planner. The module has no p3dx code: it sees only this header.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace p3dx::planning::ompl_module {

enum class Algorithm { kRrtStar, kPrm, kBitStar };

struct SearchSpace {
  Eigen::Vector2d lo;  // world bounding box (m)
  Eigen::Vector2d hi;
  double check_resolution_m = 0.0;  // motions are checked this often
  Algorithm algorithm = Algorithm::kRrtStar;
  std::function<bool(const Eigen::Vector2d&)> valid;  // the state validity test (world m)
};

enum class Outcome { kExact, kTimeout, kNoPath, kCancelled };

struct SearchResult {
  Outcome outcome = Outcome::kNoPath;
  std::string status;                         // OMPL's status, for messages
  std::vector<Eigen::Vector2d> simplified;    // simplified, then interpolated (kExact only)
  std::vector<Eigen::Vector2d> unsimplified;  // as found (kExact only)
};

class Search {
 public:
  virtual ~Search() = default;
  /// One search from start to goal: anytime for time_limit_s, up to give_up_factor times that
  /// without an exact solution; a raised *cancel ends it.
  virtual SearchResult solve(const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                             double time_limit_s, double give_up_factor,
                             const std::atomic<bool>* cancel) = 0;
  /// The simplified path's points are at most this far apart (m).
  static constexpr double kMaxPointSpacing = 0.5;
};

/// The module's entry point (extern "C", found by name): a new search over @p space, OMPL's
/// process-wide seed set to @p seed first (it takes effect only before OMPL's first random
/// generator exists).
using CreateSearch = Search* (*)(const SearchSpace& space, unsigned seed);
inline constexpr const char* kCreateSearchSymbol = "p3dx_ompl_create_search";

}  // namespace p3dx::planning::ompl_module
