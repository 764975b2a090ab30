# Avoidance: the local obstacle layer (what the sonars see that the map does not), the guard
# step of the control loop (stop zone, waiting, bumps) and the replanning around what blocks.
p3dx_add_library(avoidance
  SOURCES local_layer.cpp guard.cpp replanner.cpp give_way.cpp
  PUBLIC_DEPS p3dx::control p3dx::mission p3dx::map p3dx::trajectory p3dx::geometry p3dx::robot)
