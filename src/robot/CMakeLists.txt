p3dx_add_library(robot SOURCES clock.cpp sonar_sequence.cpp PUBLIC_DEPS p3dx::geometry)
