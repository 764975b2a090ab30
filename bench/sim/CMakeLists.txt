add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE p3dx::sim p3dx::mission p3dx_test_support benchmark::benchmark
                      p3dx_warnings)
# lap_driver.hpp: the lap follower shared with the tests.
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR}/test/sim)
target_compile_definitions(sim_bench PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
