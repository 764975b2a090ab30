p3dx_add_test(mission_test SOURCES mission_test.cpp LIBS p3dx::planning p3dx::map)
