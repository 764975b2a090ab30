p3dx_add_app(p3view SOURCES main.cpp
  LIBS p3dx::view p3dx::telemetry p3dx::auth p3dx::map CLI11::CLI11 Threads::Threads)
# Where the page lives in the source tree (the installed copy, share/p3view beside the
# binary's prefix, is looked for first).
target_compile_definitions(p3view PRIVATE P3VIEW_SOURCE_SHARE="${PROJECT_SOURCE_DIR}/share/p3view")
install(FILES ${PROJECT_SOURCE_DIR}/share/p3view/index.html
        DESTINATION ${CMAKE_INSTALL_DATADIR}/p3view)
