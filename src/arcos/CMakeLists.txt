p3dx_add_library(arcos SOURCES packet.cpp sip.cpp transport.cpp crash_stop.cpp arcos_robot.cpp emulator.cpp
                 PUBLIC_DEPS p3dx::robot p3dx::geometry Threads::Threads
                 PRIVATE_DEPS spdlog::spdlog)
# The emulator's bridge to the simulator physics (only when the sim module is built).
if(TARGET p3dx::sim)
  p3dx_add_library(arcos_sim SOURCES sim_world.cpp PUBLIC_DEPS p3dx::arcos p3dx::sim)
endif()
