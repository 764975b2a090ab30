# The daemon module: configuration, the control loop, threads, run summary. It depends on every
# other module; while some are still missing, only the parts that can build are compiled.
set(_daemon_core_deps map planning trajectory localization)
set(_daemon_loop_deps control sim telemetry arcos)
set(_missing "")
foreach(m ${_daemon_core_deps})
  if(NOT TARGET p3dx::${m})
    list(APPEND _missing ${m})
  endif()
endforeach()
if(_missing)
  message(STATUS "p3dx daemon: waiting for modules ${_missing}")
  return()
endif()

set(_daemon_sources config.cpp yaml_section.cpp loop_stats.cpp run_summary.cpp)
set(_daemon_public p3dx::geometry p3dx::robot p3dx::map p3dx::planning p3dx::trajectory
    p3dx::localization)
set(P3DX_DAEMON_FULL ON PARENT_SCOPE)
set(P3DX_DAEMON_FULL ON)
foreach(m ${_daemon_loop_deps})
  if(NOT TARGET p3dx::${m})
    set(P3DX_DAEMON_FULL OFF PARENT_SCOPE)
    set(P3DX_DAEMON_FULL OFF)
  endif()
endforeach()
if(P3DX_DAEMON_FULL)
  list(APPEND _daemon_sources tracker.cpp control_loop.cpp daemon.cpp command_listener.cpp)
  list(APPEND _daemon_public p3dx::control p3dx::sim p3dx::telemetry p3dx::arcos)
endif()

p3dx_add_library(daemon SOURCES ${_daemon_sources}
                 PUBLIC_DEPS ${_daemon_public} Threads::Threads
                 PRIVATE_DEPS yaml-cpp)
