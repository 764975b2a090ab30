if(TARGET p3dx::arcos_sim)
  p3dx_add_app(p3dx-emu SOURCES main.cpp LIBS p3dx::arcos_sim p3dx::map CLI11::CLI11 Threads::Threads)
endif()
