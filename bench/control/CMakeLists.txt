add_executable(control_bench control_cycle_bench.cpp)
target_link_libraries(control_bench PRIVATE p3dx::control benchmark::benchmark p3dx_warnings)
