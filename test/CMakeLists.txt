foreach(module io image geometry map trajectory planning mission robot control avoidance
               localization sim arcos telemetry auth report daemon view)
  add_subdirectory(${module})
endforeach()
add_subdirectory(install)
