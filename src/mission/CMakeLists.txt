# The mission: chains planned legs, shortens them, interpolates and checks the trajectory.
p3dx_add_library(mission SOURCES mission.cpp waypoints.cpp
                 PUBLIC_DEPS p3dx::planning p3dx::trajectory p3dx::map p3dx::geometry
                 PRIVATE_DEPS p3dx::io)
