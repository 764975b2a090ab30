# What several tests (and benches) share: a waypoint follower for simulated laps, a blocking
# publisher, a subprocess runner, grids drawn in code, the daemon tests' fake robot and clock
# (fake_robot.hpp). Includes are "support/<file>.hpp".
add_library(p3dx_test_support STATIC subprocess.cpp waypoint_follower.cpp)
target_include_directories(p3dx_test_support PUBLIC ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(p3dx_test_support PUBLIC p3dx::geometry p3dx::map p3dx::robot p3dx::telemetry
                      GTest::gtest PRIVATE p3dx_warnings)
