# The LCM message types (lcmtypes/*.lcm) are generated here rather than in lcmtypes/, because the
# top-level build adds lcmtypes/ after the src/ modules and this library needs the headers.
set(P3DX_LCM_TYPES state_t sonar_t plan_t status_t command_t reply_t avoidance_t sim_truth_t particles_t)
set(P3DX_LCM_TYPES ${P3DX_LCM_TYPES} PARENT_SCOPE)  # the jar test checks each
set(P3DX_LCM_DIR ${PROJECT_SOURCE_DIR}/lcmtypes)
set(P3DX_LCM_GEN_DIR ${PROJECT_BINARY_DIR}/generated/lcmtypes)

find_program(P3DX_LCM_GEN lcm-gen)
if(NOT P3DX_LCM_GEN)
  message(FATAL_ERROR "lcm-gen not found: install liblcm-bin (scripts/setup)")
endif()

set(_lcm_files "")
set(_lcm_hpps "")
foreach(type ${P3DX_LCM_TYPES})
  list(APPEND _lcm_files ${P3DX_LCM_DIR}/${type}.lcm)
  list(APPEND _lcm_hpps ${P3DX_LCM_GEN_DIR}/p3dx/${type}.hpp)
endforeach()

add_custom_command(
  OUTPUT ${_lcm_hpps}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${P3DX_LCM_GEN_DIR}
  COMMAND ${P3DX_LCM_GEN} --cpp --cpp-std=c++11 --cpp-hpath ${P3DX_LCM_GEN_DIR} ${_lcm_files}
  DEPENDS ${_lcm_files}
  COMMENT "lcm-gen: C++ headers of the p3dx LCM types"
  VERBATIM)
add_custom_target(p3dx_lcmtypes_cpp DEPENDS ${_lcm_hpps})

# The generated headers, as a target (SYSTEM: generated code is not held to our warnings).
add_library(p3dx_lcmtypes INTERFACE)
add_library(p3dx::lcmtypes ALIAS p3dx_lcmtypes)
set_target_properties(p3dx_lcmtypes PROPERTIES EXPORT_NAME lcmtypes)
target_include_directories(p3dx_lcmtypes SYSTEM INTERFACE $<BUILD_INTERFACE:${P3DX_LCM_GEN_DIR}>
                                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(p3dx_lcmtypes INTERFACE PkgConfig::LCM)
add_dependencies(p3dx_lcmtypes p3dx_lcmtypes_cpp)
install(TARGETS p3dx_lcmtypes EXPORT p3dxTargets)
install(FILES ${_lcm_hpps} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/p3dx)
install(FILES ${_lcm_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/p3dx/lcmtypes)
# LCM's lcm_coretypes.h (1.3.1, Debian 12) decodes a double by storing through an int64_t* into
# it; under -O2's strict aliasing GCC 12 may drop those stores where the decoder is inlined
# (seen: every double of a decoded state_t read 0 in a test, its flags and utime right). Every
# user of the generated types gets the one flag that makes that code well-defined for GCC.
target_compile_options(p3dx_lcmtypes INTERFACE -fno-strict-aliasing)

# The Java jar for lcm-spy (scripts/lcm-spy), when a JDK and Debian's lcm.jar are present.
option(P3DX_LCM_JAVA "Build the Java jar of the LCM types for lcm-spy when a JDK is present" ON)
find_program(P3DX_JAVAC javac)
find_program(P3DX_JAR jar)
find_file(P3DX_LCM_JAVA_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java NO_DEFAULT_PATH)
if(P3DX_LCM_JAVA AND P3DX_JAVAC AND P3DX_JAR AND P3DX_LCM_JAVA_JAR)
  set(_java_dir ${PROJECT_BINARY_DIR}/generated/lcmtypes_java)
  set(P3DX_LCM_TYPES_JAR ${PROJECT_BINARY_DIR}/lcmtypes/p3dx_lcmtypes.jar
      CACHE INTERNAL "Jar of the p3dx LCM types")
  set(_java_srcs "")
  foreach(type ${P3DX_LCM_TYPES})
    list(APPEND _java_srcs ${_java_dir}/src/p3dx/${type}.java)
  endforeach()
  add_custom_command(
    OUTPUT ${P3DX_LCM_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_java_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_java_dir}/src ${_java_dir}/classes
            ${PROJECT_BINARY_DIR}/lcmtypes
    COMMAND ${P3DX_LCM_GEN} --java --jpath ${_java_dir}/src ${_lcm_files}
    COMMAND ${P3DX_JAVAC} -nowarn -cp ${P3DX_LCM_JAVA_JAR} -d ${_java_dir}/classes ${_java_srcs}
    COMMAND ${P3DX_JAR} cf ${P3DX_LCM_TYPES_JAR} -C ${_java_dir}/classes .
    DEPENDS ${_lcm_files}
    COMMENT "lcm-gen + javac: ${P3DX_LCM_TYPES_JAR} (for lcm-spy)"
    VERBATIM)
  add_custom_target(p3dx_lcmtypes_java ALL DEPENDS ${P3DX_LCM_TYPES_JAR})
  install(FILES ${P3DX_LCM_TYPES_JAR} DESTINATION ${CMAKE_INSTALL_DATADIR}/java)
else()
  message(STATUS "p3dx telemetry: no JDK or lcm.jar, the lcm-spy jar is not built")
endif()

p3dx_add_library(telemetry
  SOURCES
    messages.cpp
    lcm_publisher.cpp
    memory_publisher.cpp
    fanout_publisher.cpp
    log_file.cpp
    telemetry_worker.cpp
    message_json.cpp
    lcm_subscriber.cpp
    udpm_filter.cpp
    channel_table.cpp
    robot_channels.cpp
  PUBLIC_DEPS p3dx::io p3dx::lcmtypes PkgConfig::LCM Threads::Threads)
