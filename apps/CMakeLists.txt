foreach(app p3plan p3dxd p3spy p3report p3dx-emu p3cmd)
  add_subdirectory(${app})
endforeach()
