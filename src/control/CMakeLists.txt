# Control maths: tracking laws, nearest point, sonar reactions, posture regulation, limits.
p3dx_add_library(control
  SOURCES tracking_law.cpp posture_regulation.cpp nearest_point.cpp sonar_reaction.cpp limits.cpp
  PUBLIC_DEPS p3dx::geometry p3dx::trajectory)
