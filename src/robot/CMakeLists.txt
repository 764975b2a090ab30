p3dx_add_library(robot SOURCES clock.cpp PUBLIC_DEPS p3dx::geometry)
