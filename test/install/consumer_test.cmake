# ctest script (test/install/CMakeLists.txt): installs the build tree BUILD into a fresh prefix,
# then configures, builds and runs test/install/consumer against that prefix and against the
# build tree itself (p3dx_DIR). Any failing step fails the test with its output.
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
step("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(f bin/p3plan include/p3dx/planning/path_planner.hpp include/p3dx/state_t.hpp
          lib/cmake/p3dx/p3dxConfig.cmake share/p3dx/maps/fifth_floor.yaml
          share/p3dx/lcmtypes/state_t.lcm etc/p3dx/lab.yaml lib/systemd/system/p3dxd@.service
          lib/p3dx/libp3dx_planning_ompl.so)
  if(NOT EXISTS ${WORK}/prefix/${f})
    message(FATAL_ERROR "cmake --install did not install ${f}")
  endif()
endforeach()
file(READ ${WORK}/prefix/etc/p3dx/lab.yaml lab)
if(NOT lab MATCHES "map: ${WORK}/prefix/share/p3dx/maps/fifth_floor.yaml")
  message(FATAL_ERROR "the installed lab.yaml does not name the installed map:\n${lab}")
endif()

foreach(kind prefix build)
  if(kind STREQUAL prefix)
    set(where -DCMAKE_PREFIX_PATH=${WORK}/prefix)
  else()
    set(where -Dp3dx_DIR=${BUILD})
  endif()
  step("configure against the ${kind}" ${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/${kind} -G Ninja
       ${where} "-DCMAKE_CXX_FLAGS=${FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${FLAGS}")
  step("build against the ${kind}" ${CMAKE_COMMAND} --build ${WORK}/${kind})
  step("run the consumer built against the ${kind}" ${WORK}/${kind}/consumer)
  if(NOT step_output MATCHES "^status 0 points")
    message(FATAL_ERROR "unexpected output: ${step_output}")
  endif()
endforeach()
