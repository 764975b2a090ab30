add_executable(telemetry_bench telemetry_bench.cpp)
target_link_libraries(telemetry_bench PRIVATE p3dx::telemetry p3dx_test_support benchmark::benchmark p3dx_warnings)
