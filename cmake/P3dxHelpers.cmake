include(GNUInstallDirs)

# p3dx_add_library(<module> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the target p3dx_<module> (alias p3dx::<module>) with the public include dir, installed
# and exported as p3dx::<module> (cmake/p3dxConfig.cmake.in).
function(p3dx_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(p3dx_${module} STATIC ${ARG_SOURCES})
  add_library(p3dx::${module} ALIAS p3dx_${module})
  set_target_properties(p3dx_${module} PROPERTIES EXPORT_NAME ${module})
  target_include_directories(p3dx_${module} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The warnings are this build's business, not a consumer's.
  target_link_libraries(p3dx_${module} PUBLIC ${ARG_PUBLIC_DEPS}
                        PRIVATE $<BUILD_INTERFACE:p3dx_warnings> ${ARG_PRIVATE_DEPS})
  install(TARGETS p3dx_${module} EXPORT p3dxTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# p3dx_add_module(<target> FOR <library> DEFINE <prefix> SOURCES ... LIBS ...): an optional part
# built as a module (include/p3dx/io/module.hpp) under <build>/lib/p3dx, installed in
# <libdir>/p3dx, built whenever <library> is; <library>'s sources get <prefix>_MODULE, an
# io::ModuleLocation initializer for finding it.
function(p3dx_add_module target)
  cmake_parse_arguments(ARG "" "FOR;DEFINE" "SOURCES;LIBS" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} p3dx_warnings)
  # Only the entry points (marked visibility default) are exported. The p3dx static libraries
  # cannot be linked in (their code is for position-independent executables): a module gets
  # what it needs from its caller.
  set_target_properties(${target} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/lib/p3dx")
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/p3dx)
  add_dependencies(${ARG_FOR} ${target})
  set(file "lib${target}.so")
  target_compile_definitions(${ARG_FOR} PRIVATE
    "${ARG_DEFINE}_MODULE={\"${file}\", \"${CMAKE_INSTALL_LIBDIR}\", \"$<TARGET_FILE:${target}>\", \"${CMAKE_INSTALL_FULL_LIBDIR}/p3dx/${file}\"}")
endfunction()

# p3dx_add_test(<name> SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
# One GoogleTest executable registered with ctest; runs from the source dir so tests find maps/.
function(p3dx_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main p3dx_warnings)
  target_compile_definitions(${name} PRIVATE P3DX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             P3DX_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  # The timeouts catch hangs. The sanitizer tree (Debug, ASan + UBSan) runs the simulated laps
  # 10 to 20 times slower: the public-map round trips took 521 s of the 600 on the shared 2-core
  # machine, so there every timeout is tripled.
  if(P3DX_SANITIZE)
    math(EXPR ARG_TIMEOUT "${ARG_TIMEOUT} * 3")
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
endfunction()

# p3dx_add_app(<name> SOURCES ... LIBS ...)
function(p3dx_add_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} p3dx_app_common p3dx_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  p3dx_add_man_page(${name})
endfunction()

# p3dx_add_man_page(<program>): <program>.1 from its --help and --version (help2man), installed
# in man1; nothing when help2man is missing (scripts/setup installs it), nor in the sanitizer and
# fuzz builds (their programs run under ASan, whose exit-time leak check is not help2man's
# business, and nobody packages them).
find_program(P3DX_HELP2MAN help2man)
function(p3dx_add_man_page name)
  if(NOT P3DX_HELP2MAN OR P3DX_SANITIZE OR P3DX_FUZZ)
    return()
  endif()
  set(page ${PROJECT_BINARY_DIR}/man/${name}.1)
  add_custom_command(
    OUTPUT ${page}.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
    COMMAND ${P3DX_HELP2MAN} --no-info --no-discard-stderr --section=1 --source=p3dx
            --version-option=--version --help-option=--help --output=${page} $<TARGET_FILE:${name}>
    COMMAND gzip -n -9 -f ${page}
    DEPENDS ${name}
    COMMENT "help2man: ${name}.1"
    VERBATIM)
  add_custom_target(${name}_man ALL DEPENDS ${page}.gz)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endfunction()
