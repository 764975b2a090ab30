p3dx_add_test(map_test SOURCES occupancy_grid_test.cpp map_io_test.cpp config_space_test.cpp
              distance_transform_test.cpp
              LIBS p3dx::map p3dx_test_support)
p3dx_add_test(map_limits_test SOURCES map_limits_test.cpp LIBS p3dx::map p3dx_test_support
              TIMEOUT 60)
