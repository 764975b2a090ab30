p3dx_add_test(geometry_test SOURCES pose2_test.cpp sincos_test.cpp LIBS p3dx::geometry)
