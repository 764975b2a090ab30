add_executable(localization_bench filter_update_bench.cpp path_check_bench.cpp)
target_link_libraries(localization_bench PRIVATE p3dx::localization p3dx_test_support
                      benchmark::benchmark benchmark::benchmark_main p3dx_warnings)
target_include_directories(localization_bench PRIVATE ${PROJECT_SOURCE_DIR}/test/localization)
target_compile_definitions(localization_bench PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(mcl_trials mcl_trials.cpp)
target_link_libraries(mcl_trials PRIVATE p3dx::localization p3dx::sim p3dx::mission p3dx_test_support
                      p3dx_warnings)
target_include_directories(mcl_trials PRIVATE ${PROJECT_SOURCE_DIR}/test/localization)
target_compile_definitions(mcl_trials PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
