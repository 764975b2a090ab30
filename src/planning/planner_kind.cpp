#include "p3dx/planning/planner_kind.hpp"

namespace p3dx::planning {

const std::vector<std::pair<std::string, PlannerKind>>& plannerNames() {
  static const std::vector<std::pair<std::string, PlannerKind>> names{
      {"quadtree", PlannerKind::kQuadtree},
      {"rrtstar", PlannerKind::kRrtStar},
      {"prm", PlannerKind::kPrm},
      {"bitstar", PlannerKind::kBitStar}};
  return names;
}

const std::string& plannerName(PlannerKind kind) {
  for (const auto& [name, k] : plannerNames()) {
    if (k == kind) return name;
  }
  return plannerNames().front().first;  // unreachable: every kind is in the table
}

}  // namespace p3dx::planning
