p3dx_add_test(daemon_config_test SOURCES config_test.cpp LIBS p3dx::daemon)
p3dx_add_test(daemon_loop_stats_test SOURCES loop_stats_test.cpp LIBS p3dx::daemon)
p3dx_add_test(daemon_relocalization_test SOURCES relocalization_test.cpp LIBS p3dx::daemon)
p3dx_add_test(daemon_control_loop_test SOURCES control_loop_test.cpp
              LIBS p3dx::daemon p3dx_test_support)
p3dx_add_test(daemon_lap_test SOURCES lap_test.cpp LIBS p3dx::daemon)
p3dx_add_test(daemon_stop_zone_test SOURCES stop_zone_test.cpp LIBS p3dx::daemon)
p3dx_add_test(daemon_avoidance_step_test SOURCES avoidance_step_test.cpp LIBS p3dx::daemon)
p3dx_add_test(daemon_command_listener_test SOURCES command_listener_test.cpp
              LIBS p3dx::daemon p3dx_test_support)
# The 20-seed field lap runs on every core (about 16 s on 2 cores in RelWithDebInfo); the
# kidnapped robot (3 seeds with the path check, one without) adds about 30 s on one.
p3dx_add_test(daemon_localization_lap_test SOURCES localization_lap_test.cpp
              LIBS p3dx::daemon Threads::Threads)
# Round trips on the public scan-built maps (not in the repository; skipped without them):
# 22 fast-mode runs on every core, about 30 s of CPU on 2 cores in RelWithDebInfo.
set(P3DX_SHARED_MAPS "${PROJECT_SOURCE_DIR}/../shared/maps"
    CACHE PATH "folder holding the public ROS maps (willow_garage.yaml, ...)")
p3dx_add_test(daemon_public_maps_test SOURCES public_maps_test.cpp
              LIBS p3dx::daemon Threads::Threads)
target_compile_definitions(daemon_public_maps_test PRIVATE P3DX_SHARED_MAPS="${P3DX_SHARED_MAPS}")
# Real time: the daemon over the ARCOS emulator's pty, a short route and the stop zone before a
# box (about 15 s of wall time, little CPU).
p3dx_add_test(daemon_emulator_test SOURCES emulator_test.cpp
              LIBS p3dx::daemon p3dx::arcos_emulator p3dx::arcos_sim)
p3dx_add_test(daemon_p3cmd_test SOURCES p3cmd_test.cpp LIBS p3dx_test_support)
add_dependencies(daemon_p3cmd_test p3cmd)
p3dx_add_test(daemon_p3dxd_cli_test SOURCES p3dxd_cli_test.cpp LIBS p3dx_test_support Threads::Threads)
add_dependencies(daemon_p3dxd_cli_test p3dxd p3plan p3spy p3report p3dx-emu p3cmd)
# Real time: p3dxd over the emulator's pty, killed three ways (about 10 s of wall time).
p3dx_add_test(daemon_crash_stop_test SOURCES crash_stop_test.cpp LIBS p3dx::arcos_emulator
              TIMEOUT 120)
add_dependencies(daemon_crash_stop_test p3dxd)
# Real time: two daemons on one pty, SIGTERM during the handshake (about 5 s of wall time).
p3dx_add_test(daemon_serial_port_test SOURCES serial_port_test.cpp
              LIBS p3dx::arcos_emulator p3dx_test_support
              TIMEOUT 120)
add_dependencies(daemon_serial_port_test p3dxd)
p3dx_add_test(daemon_p3dxd_input_test SOURCES p3dxd_input_test.cpp TIMEOUT 120)
add_dependencies(daemon_p3dxd_input_test p3dxd)
# The real udpm transport between processes, inside a private network namespace.
p3dx_add_test(daemon_udpm_netns_test SOURCES udpm_netns_test.cpp LIBS p3dx_test_support TIMEOUT 120)
add_dependencies(daemon_udpm_netns_test p3dxd p3spy p3report)
# Real time: p3dxd as a service and p3cmd over udpm in a private network namespace (about
# 90 s of wall time, little CPU).
p3dx_add_test(daemon_service_test SOURCES service_test.cpp
              LIBS p3dx::telemetry p3dx_test_support Threads::Threads TIMEOUT 300)
add_dependencies(daemon_service_test p3dxd p3cmd)
# p3dxd refuses a trajectory or a start pose it cannot drive (a few short fast runs).
p3dx_add_test(daemon_p3dxd_undrivable_test SOURCES p3dxd_undrivable_test.cpp
              LIBS p3dx_test_support TIMEOUT 120)
add_dependencies(daemon_p3dxd_undrivable_test p3dxd p3plan)
# p3dxd --fast --record: the log in simulated time (one fast corridor run).
p3dx_add_test(daemon_p3dxd_record_test SOURCES p3dxd_record_test.cpp
              LIBS p3dx::telemetry p3dx_test_support TIMEOUT 120)
add_dependencies(daemon_p3dxd_record_test p3dxd)
# Counts operator new on the loop's thread (replaces the global operator new: a binary of its own).
p3dx_add_test(daemon_loop_allocation_test SOURCES loop_allocation_test.cpp
              LIBS p3dx::daemon p3dx_test_support)
