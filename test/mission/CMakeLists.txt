p3dx_add_test(mission_test SOURCES mission_test.cpp LIBS p3dx::mission p3dx::map)
p3dx_add_test(p3plan_cli_test SOURCES p3plan_cli_test.cpp LIBS p3dx::trajectory p3dx_test_support)
add_dependencies(p3plan_cli_test p3plan)
