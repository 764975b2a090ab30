add_executable(planning_bench planning_bench.cpp office_map.cpp grid_astar.cpp)
target_link_libraries(planning_bench PRIVATE p3dx::planning benchmark::benchmark p3dx_warnings)
target_compile_definitions(planning_bench PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Generated floors for the whole-process benchmark (planning_process_bench).
add_executable(planning_make_floor make_floor.cpp office_map.cpp)
target_link_libraries(planning_make_floor PRIVATE p3dx::map p3dx_warnings)

# The baseline as a whole process, and the whole-process benchmark of p3plan beside it.
add_executable(planning_grid_plan grid_plan.cpp grid_astar.cpp)
target_link_libraries(planning_grid_plan PRIVATE p3dx::planning p3dx::mission p3dx::io
                      p3dx_warnings)
set(P3DX_SHARED_MAPS "${PROJECT_SOURCE_DIR}/../shared/maps"
    CACHE PATH "folder holding the public ROS maps (willow_garage.yaml, ...)")
add_executable(planning_process_bench process_bench.cpp office_map.cpp)
target_link_libraries(planning_process_bench PRIVATE p3dx::map benchmark::benchmark p3dx_warnings)
target_compile_definitions(planning_process_bench PRIVATE
  P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" P3DX_BENCH_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  P3DX_SHARED_MAPS="${P3DX_SHARED_MAPS}" P3DX_P3PLAN="$<TARGET_FILE:p3plan>"
  P3DX_GRID_PLAN="$<TARGET_FILE:planning_grid_plan>")
add_dependencies(planning_process_bench p3plan planning_grid_plan)
