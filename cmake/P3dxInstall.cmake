# What `cmake --install` and `cpack -G DEB` put where (docs/install.md): the programs and their
# man pages, the static libraries with their headers and the exported CMake package, the LCM
# types (.lcm, generated headers, the Java jar), the maps, the configurations and the systemd
# unit. The libraries, programs and LCM types install themselves where they are defined.
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/p3dx DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/include/p3dx/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/p3dx)

# The CMake package, for the build tree (-Dp3dx_DIR=<build>) and the install prefix.
set(P3DX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/p3dx)
install(EXPORT p3dxTargets NAMESPACE p3dx:: DESTINATION ${P3DX_CMAKE_DIR})
export(EXPORT p3dxTargets NAMESPACE p3dx:: FILE ${PROJECT_BINARY_DIR}/p3dxTargets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/p3dxConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/p3dxConfig.cmake
                              INSTALL_DESTINATION ${P3DX_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/p3dxConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/p3dxConfig.cmake ${PROJECT_BINARY_DIR}/p3dxConfigVersion.cmake
        DESTINATION ${P3DX_CMAKE_DIR})

# Maps, and the configurations with their map paths pointing there.
set(P3DX_DATA_DIR ${CMAKE_INSTALL_DATADIR}/p3dx)
install(FILES ${PROJECT_SOURCE_DIR}/maps/corridor_test.pgm ${PROJECT_SOURCE_DIR}/maps/corridor_test.yaml
              ${PROJECT_SOURCE_DIR}/maps/corridor_test_mission.txt
              ${PROJECT_SOURCE_DIR}/maps/fifth_floor.pgm ${PROJECT_SOURCE_DIR}/maps/fifth_floor.yaml
              ${PROJECT_SOURCE_DIR}/maps/fifth_floor_mission.txt
        DESTINATION ${P3DX_DATA_DIR}/maps)
# The configurations and the systemd unit p3dxd@.service (one instance per configuration:
# p3dxd@lab runs lab.yaml) name paths that are decided when installing, from the prefix then in
# use: /etc/p3dx for /usr (the package), <prefix>/etc/p3dx otherwise.
set(P3DX_CONFIGS lab.yaml serial.yaml service.yaml tcp.yaml)
install(CODE "set(P3DX_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
set(P3DX_CONFIGS \"${P3DX_CONFIGS}\")
set(P3DX_STAGE \"${PROJECT_BINARY_DIR}/install-stage\")")
install(SCRIPT ${PROJECT_SOURCE_DIR}/cmake/P3dxInstallEtc.cmake)

install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The Debian package: `cpack -G DEB` in the build tree (scripts/package checks it).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME p3dx)
set(CPACK_PACKAGE_VENDOR "p3dx")
set(CPACK_PACKAGE_CONTACT "p3dx maintainers <p3dx@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "navigation for the Pioneer P3-DX: planner, daemon, tools")
set(CPACK_PACKAGE_DESCRIPTION
    "p3plan plans a trajectory on a ROS occupancy map; p3dxd drives a Pioneer P3-DX (or its\nsimulator) along it with sonar reactions and MCL localization and publishes LCM telemetry;\np3spy, p3report, p3cmd and p3dx-emu inspect, report, command and emulate.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_SET_DESTDIR ON)  # the install runs with the prefix /usr, so /etc/p3dx is /etc/p3dx
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-java, libjchart2d-java")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/packaging/postinst
    ${PROJECT_SOURCE_DIR}/packaging/postrm ${PROJECT_BINARY_DIR}/packaging/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
list(TRANSFORM P3DX_CONFIGS PREPEND /etc/p3dx/ OUTPUT_VARIABLE _conffiles)
list(JOIN _conffiles "\n" _conffiles)
file(WRITE ${PROJECT_BINARY_DIR}/packaging/conffiles "${_conffiles}\n")
include(CPack)
