# Control maths: tracking laws, nearest point, sonar reactions, posture regulation, limits.
# Uses trajectory::Sample (header-only) and the P3-DX sonar angles (header-only); links the
# trajectory library when it is defined.
#
# TEMPORARY guard (remove once src/daemon/tracker.cpp exists): src/daemon/CMakeLists.txt adds
# tracker.cpp to its sources as soon as p3dx::control is defined, and configure fails while that
# file is missing. Until then the control target is not defined in the full tree.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/daemon/CMakeLists.txt
   AND NOT EXISTS ${PROJECT_SOURCE_DIR}/src/daemon/tracker.cpp)
  message(STATUS "p3dx control: waiting for src/daemon/tracker.cpp (see src/control/CMakeLists.txt)")
  return()
endif()
set(_control_deps p3dx::geometry)
if(TARGET p3dx::trajectory)
  list(APPEND _control_deps p3dx::trajectory)
endif()
p3dx_add_library(control
  SOURCES tracking_law.cpp posture_regulation.cpp nearest_point.cpp sonar_reaction.cpp limits.cpp
  PUBLIC_DEPS ${_control_deps})
