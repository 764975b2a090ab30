# The install tree and the exported CMake package, as a project outside p3dx uses them.
set(_flags "")
if(P3DX_SANITIZE)
  set(_flags "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer_test
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work "-DFLAGS=${_flags}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(install_consumer_test PROPERTIES TIMEOUT 300 LABELS install)

# The types jar for lcm-spy, when the build made one (a JDK and liblcm-java: scripts/setup).
find_program(P3DX_JAVA java)
if(P3DX_LCM_TYPES_JAR AND P3DX_JAVA)
  add_test(NAME lcm_spy_jar_test
           COMMAND ${CMAKE_COMMAND} -DJAVA=${P3DX_JAVA} -DJAR=${P3DX_LCM_TYPES_JAR}
                   "-DTYPES=${P3DX_LCM_TYPES}" -DSPY=${PROJECT_SOURCE_DIR}/scripts/lcm-spy
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/lcm_spy_jar_test.cmake)
  set_tests_properties(lcm_spy_jar_test PROPERTIES TIMEOUT 120 LABELS install)
endif()
