p3dx_add_library(arcos SOURCES packet.cpp sip.cpp fd_io.cpp transport.cpp crash_stop.cpp
                 handshake.cpp driver_params.cpp arcos_robot.cpp
                 PUBLIC_DEPS p3dx::robot p3dx::geometry Threads::Threads
                 PRIVATE_DEPS spdlog::spdlog)
# The robot side (tests, p3dx-emu), kept out of the driver library.
p3dx_add_library(arcos_emulator SOURCES emu_world.cpp emu_packets.cpp emu_controller.cpp
                 emu_faults.cpp emu_endpoint.cpp emulator.cpp
                 PUBLIC_DEPS p3dx::arcos p3dx::geometry Threads::Threads)
# The emulator's bridge to the simulator physics.
p3dx_add_library(arcos_sim SOURCES sim_world.cpp PUBLIC_DEPS p3dx::arcos_emulator p3dx::sim)
