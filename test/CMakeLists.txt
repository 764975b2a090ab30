# One folder a part, each with its own CMakeLists.txt, so parts land independently.
foreach(part geometry map trajectory planning mission robot control localization sim arcos telemetry daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
