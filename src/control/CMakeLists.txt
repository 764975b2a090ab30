# Control maths: tracking laws, nearest point, sonar reactions, posture regulation, limits.
# Uses trajectory::Sample and the P3-DX sonar angles (both header-only); links the trajectory
# library when it is defined.
set(_control_deps p3dx::geometry)
if(TARGET p3dx::trajectory)
  list(APPEND _control_deps p3dx::trajectory)
endif()
p3dx_add_library(control
  SOURCES tracking_law.cpp posture_regulation.cpp nearest_point.cpp sonar_reaction.cpp limits.cpp
  PUBLIC_DEPS ${_control_deps})
