# The daemon module: configuration, the control loop and its pieces, the wiring of a run,
# threads, run summary.
p3dx_add_library(daemon
  SOURCES config.cpp yaml_section.cpp loop_stats.cpp run_summary.cpp run_figures.cpp
          run_messages.cpp robot_fault.cpp progress_watchdog.cpp avoidance_step.cpp relocalization.cpp control_loop.cpp
          wiring.cpp daemon.cpp command_listener.cpp service.cpp progress_lines.cpp
  PUBLIC_DEPS p3dx::geometry p3dx::robot p3dx::map p3dx::planning p3dx::mission p3dx::trajectory
              p3dx::localization p3dx::control p3dx::avoidance p3dx::sim p3dx::telemetry p3dx::arcos
              p3dx::auth
              Threads::Threads
  PRIVATE_DEPS p3dx::io yaml-cpp)
