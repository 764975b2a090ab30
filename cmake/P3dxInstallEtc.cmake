# Install-time script (cmake/P3dxInstall.cmake), run with the prefix of this install:
# - the configurations of config/, their `../maps/` paths pointing at the installed maps, into
#   /etc/p3dx when the prefix is /usr and <prefix>/etc/p3dx otherwise;
# - the systemd unit p3dxd@.service naming the installed p3dxd and that directory.
# DESTDIR (cpack) is applied by file(INSTALL).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(P3DX_ETC /etc/p3dx)
else()
  set(P3DX_ETC ${CMAKE_INSTALL_PREFIX}/etc/p3dx)
endif()
set(P3DX_BINDIR ${CMAKE_INSTALL_PREFIX}/bin)
set(_maps ${CMAKE_INSTALL_PREFIX}/share/p3dx/maps)
file(MAKE_DIRECTORY ${P3DX_STAGE}/etc)
set(_files "")
foreach(c ${P3DX_CONFIGS})
  file(READ ${P3DX_SOURCE_DIR}/config/${c} text)
  string(REPLACE "../maps/" "${_maps}/" text "${text}")
  string(REPLACE "paths are relative to this file" "the maps are in ${_maps}" text "${text}")
  file(WRITE ${P3DX_STAGE}/etc/${c} "${text}")
  list(APPEND _files ${P3DX_STAGE}/etc/${c})
endforeach()
file(INSTALL DESTINATION ${P3DX_ETC} TYPE FILE FILES ${_files})
configure_file(${P3DX_SOURCE_DIR}/packaging/p3dxd@.service.in ${P3DX_STAGE}/p3dxd@.service @ONLY)
file(INSTALL DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/systemd/system TYPE FILE
     FILES ${P3DX_STAGE}/p3dxd@.service)
