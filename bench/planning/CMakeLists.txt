add_executable(planning_bench planning_bench.cpp office_map.cpp grid_astar.cpp)
target_link_libraries(planning_bench PRIVATE p3dx::planning benchmark::benchmark p3dx_warnings)
target_compile_definitions(planning_bench PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
