foreach(module planning control sim localization telemetry daemon)
  add_subdirectory(${module})
endforeach()
