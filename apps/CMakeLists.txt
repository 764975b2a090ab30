# One folder a part, each with its own CMakeLists.txt, so parts land independently.
foreach(part p3plan p3dxd p3spy p3report p3dx-emu p3cmd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
