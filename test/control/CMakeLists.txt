p3dx_add_test(control_test
  SOURCES tracking_law_test.cpp nearest_point_test.cpp sonar_reaction_test.cpp limits_test.cpp
          posture_regulation_test.cpp
  LIBS p3dx::control
  TIMEOUT 60)
# The tracker's composition of the control functions (corners, the ramp, the end of the run).
p3dx_add_test(control_tracker_test SOURCES tracker_test.cpp LIBS p3dx::control TIMEOUT 60)
# The project's maps as the map module reads them (maps/ belongs to the control engineer).
p3dx_add_test(fifth_floor_map_test SOURCES fifth_floor_map_test.cpp LIBS p3dx::map TIMEOUT 60)
# The default law on the planned fifth-floor mission (needs the mission library).
p3dx_add_test(control_fifth_floor_lap_test SOURCES fifth_floor_lap_test.cpp
  LIBS p3dx::control p3dx::mission p3dx::map TIMEOUT 120)
# The collision monitor (the stop zone of the avoidance).
p3dx_add_test(control_collision_monitor_test SOURCES collision_monitor_test.cpp
  LIBS p3dx::control TIMEOUT 60)
