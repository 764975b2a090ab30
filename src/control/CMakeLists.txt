# Control: tracking laws, nearest point, sonar reactions, posture regulation, limits, the
# collision monitor, and the tracker composing them per cycle (it uses the robot's state and
# command types).
p3dx_add_library(control
  SOURCES tracking_law.cpp posture_regulation.cpp nearest_point.cpp sonar_reaction.cpp limits.cpp
          collision_monitor.cpp tracker.cpp
  PUBLIC_DEPS p3dx::geometry p3dx::robot p3dx::trajectory)
