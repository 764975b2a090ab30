foreach(module geometry map trajectory planning mission robot control localization sim arcos
               telemetry daemon)
  add_subdirectory(${module})
endforeach()
