p3dx_add_test(robot_clock_test SOURCES clock_test.cpp LIBS p3dx::robot)
