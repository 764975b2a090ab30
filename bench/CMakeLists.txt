# One folder a part, each with its own CMakeLists.txt, so parts land independently.
foreach(part planning control sim localization telemetry daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
