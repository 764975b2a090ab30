# Point-to-point planners over a configuration space (quadtree A*, OMPL) and path shortening.
p3dx_add_library(planning
  SOURCES planner_kind.cpp quadtree.cpp astar.cpp waypoint_check.cpp quadtree_planner.cpp mixed_cells.cpp
          shortening.cpp ompl_planner.cpp
  PUBLIC_DEPS p3dx::map
  PRIVATE_DEPS ${OMPL_LIBRARIES})
target_include_directories(p3dx_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# The quadtree's pass over the mask is written for the vectorizer (see src/map/CMakeLists.txt).
set_source_files_properties(quadtree.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>")
