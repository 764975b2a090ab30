if(TARGET p3dx::arcos_sim)
  p3dx_add_app(p3dx-emu SOURCES main.cpp LIBS p3dx::arcos_sim p3dx::map CLI11::CLI11 Threads::Threads)
  # --config (the daemon's YAML) when the daemon's config loader is built.
  if(TARGET p3dx::daemon)
    target_link_libraries(p3dx-emu PRIVATE p3dx::daemon)
    target_compile_definitions(p3dx-emu PRIVATE P3DX_EMU_WITH_DAEMON_CONFIG)
  endif()
endif()
