# Point-to-point planners over a configuration space (quadtree A*, OMPL) and path shortening.
p3dx_add_library(planning
  SOURCES planner_kind.cpp quadtree.cpp astar.cpp waypoint_check.cpp quadtree_planner.cpp mixed_cells.cpp
          shortening.cpp ompl_planner.cpp
  PUBLIC_DEPS p3dx::map)
# The quadtree's pass over the mask is written for the vectorizer (see src/map/CMakeLists.txt).
set_source_files_properties(quadtree.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>")
# The OMPL search, loaded by makeOmplPlanner on first use (ompl_search.hpp): programs that never
# ask for a sampling planner do not pay for linking OMPL and its libraries at start.
p3dx_add_module(p3dx_planning_ompl FOR p3dx_planning DEFINE P3DX_OMPL SOURCES ompl_module.cpp
                LIBS ${OMPL_LIBRARIES} Eigen3::Eigen)
target_include_directories(p3dx_planning_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
