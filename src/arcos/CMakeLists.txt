p3dx_add_library(arcos SOURCES packet.cpp sip.cpp transport.cpp arcos_robot.cpp emulator.cpp
                 PUBLIC_DEPS p3dx::robot p3dx::geometry Threads::Threads
                 PRIVATE_DEPS spdlog::spdlog)
