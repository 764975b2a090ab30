#pragma once
/// @file
/// The point-to-point planners a user may choose, and the names users write for them.

#include <string>
#include <utility>
#include <vector>

namespace p3dx::planning {

enum class PlannerKind { kQuadtree, kRrtStar, kPrm, kBitStar };

/// The names users write for each planner ("quadtree", "rrtstar", "prm", "bitstar"): the one
/// table p3plan, the daemon's configuration and the planners' messages use.
const std::vector<std::pair<std::string, PlannerKind>>& plannerNames();
/// The name of a planner in plannerNames().
const std::string& plannerName(PlannerKind kind);

}  // namespace p3dx::planning
