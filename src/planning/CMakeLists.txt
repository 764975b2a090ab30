# Owned by the planning engineer; mission.cpp and waypoints.cpp belong to the mission engineer.
set(planning_sources)
foreach(f quadtree.cpp astar.cpp waypoint_check.cpp quadtree_planner.cpp shortening.cpp ompl_planner.cpp
          mission.cpp waypoints.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND planning_sources ${f})
  endif()
endforeach()
if(planning_sources)
  # p3dx::trajectory is linked once it exists (mission.hpp only needs its header until then).
  set(planning_public_deps p3dx::map)
  if(TARGET p3dx::trajectory)
    list(APPEND planning_public_deps p3dx::trajectory)
  endif()
  p3dx_add_library(planning SOURCES ${planning_sources}
                   PUBLIC_DEPS ${planning_public_deps}
                   PRIVATE_DEPS ${OMPL_LIBRARIES})
  if(TARGET p3dx_planning)
    target_include_directories(p3dx_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  endif()
endif()
