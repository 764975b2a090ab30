# Control maths: tracking laws, nearest point, sonar reactions, posture regulation, limits.
# Uses trajectory::Sample and the P3-DX sonar angles (robot/p3dx_params.hpp).
p3dx_add_library(control
  SOURCES tracking_law.cpp posture_regulation.cpp nearest_point.cpp sonar_reaction.cpp limits.cpp
          collision_monitor.cpp
  PUBLIC_DEPS p3dx::geometry p3dx::robot p3dx::trajectory)
