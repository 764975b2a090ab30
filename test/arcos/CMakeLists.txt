p3dx_add_test(arcos_packet_test SOURCES packet_test.cpp LIBS p3dx::arcos TIMEOUT 60)
p3dx_add_test(arcos_sip_test SOURCES sip_test.cpp LIBS p3dx::arcos TIMEOUT 60)
p3dx_add_test(arcos_crash_stop_test SOURCES crash_stop_test.cpp LIBS p3dx::arcos Threads::Threads
              TIMEOUT 60)
p3dx_add_test(arcos_driver_emulator_test SOURCES driver_emulator_test.cpp LIBS p3dx::arcos_emulator
              TIMEOUT 120)
p3dx_add_test(arcos_sim_world_test SOURCES sim_world_test.cpp LIBS p3dx::arcos_sim p3dx::map
              TIMEOUT 60)
p3dx_add_test(arcos_emulator_parts_test SOURCES emulator_parts_test.cpp LIBS p3dx::arcos_emulator
              TIMEOUT 60)
p3dx_add_test(arcos_handshake_test SOURCES handshake_test.cpp LIBS p3dx::arcos TIMEOUT 60)
p3dx_add_test(arcos_p3dx_emu_cli_test SOURCES p3dx_emu_cli_test.cpp LIBS p3dx_test_support
              TIMEOUT 120)
add_dependencies(arcos_p3dx_emu_cli_test p3dx-emu)
