# libFuzzer targets (docs/robustness.md), built when P3DX_FUZZ is on and run by scripts/fuzz.
# Each links the module libraries it tests; they are instrumented by the top-level options.
function(p3dx_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_LIBS} p3dx_warnings)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endfunction()

p3dx_add_fuzzer(packet_receiver LIBS p3dx::arcos)
p3dx_add_fuzzer(sip_parser LIBS p3dx::arcos)
p3dx_add_fuzzer(lcm_messages LIBS p3dx::telemetry)
p3dx_add_fuzzer(log_reader LIBS p3dx::telemetry)
p3dx_add_fuzzer(config LIBS p3dx::daemon)
p3dx_add_fuzzer(waypoints LIBS p3dx::mission)
p3dx_add_fuzzer(command_listener LIBS p3dx::daemon p3dx::auth)
