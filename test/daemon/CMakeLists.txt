if(NOT TARGET p3dx::daemon)
  return()
endif()
p3dx_add_test(daemon_config_test SOURCES config_test.cpp LIBS p3dx::daemon)
