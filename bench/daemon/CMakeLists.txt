# Loop lateness in real time: the simulated lab lap at 50 Hz on a SteadyClock for 60 s.
add_executable(daemon_lateness_bench lateness_bench.cpp)
target_link_libraries(daemon_lateness_bench PRIVATE p3dx::daemon Threads::Threads p3dx_warnings)
target_compile_definitions(daemon_lateness_bench PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One tracker cycle (nearest point + law + sonar + limits), Google Benchmark.
add_executable(daemon_cycle_bench cycle_bench.cpp)
target_link_libraries(daemon_cycle_bench PRIVATE p3dx::daemon benchmark::benchmark
                      benchmark::benchmark_main p3dx_warnings)
target_compile_definitions(daemon_cycle_bench PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The kidnapped robot on the fifth-floor lap, per seed (a trial, not a test).
add_executable(kidnap_trials kidnap_trials.cpp)
target_link_libraries(kidnap_trials PRIVATE p3dx::daemon Threads::Threads p3dx_warnings)
target_compile_definitions(kidnap_trials PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
