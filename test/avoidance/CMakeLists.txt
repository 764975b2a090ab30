p3dx_add_test(avoidance_test
  SOURCES local_layer_test.cpp guard_test.cpp replanner_test.cpp give_way_test.cpp
  LIBS p3dx::avoidance
  TIMEOUT 120)
