# ctest script (test/install/CMakeLists.txt): the jar of the p3dx LCM types is what lcm-spy
# needs. lcm's own class discovery (lcm.util.ClassDiscoverer, which lcm-spy's type database
# uses) loads every type from JAR, and scripts/lcm-spy starts lcm.spy.Spy with that jar (its
# --help is the usage text; without a display that is as far as it goes).
execute_process(COMMAND ${JAVA} -cp /usr/share/java/lcm.jar:${JAR} lcm.util.ClassDiscoverer
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
foreach(t ${TYPES})
  if(NOT out MATCHES "class p3dx\\.${t}\n")
    message(FATAL_ERROR "java does not load p3dx.${t} from ${JAR} (${rc}):\n${out}\n${err}")
  endif()
endforeach()
execute_process(COMMAND env P3DX_LCM_JAR=${JAR} ${SPY} --help
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out TIMEOUT 60)
if(NOT out MATCHES "usage: lcm-spy")
  message(FATAL_ERROR "scripts/lcm-spy --help (${rc}):\n${out}")
endif()
