# What every program shares: the command-line conventions (common/cli.hpp), the version.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/include/p3dx/version.hpp @ONLY)
add_library(p3dx_app_common INTERFACE)
target_include_directories(p3dx_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_BINARY_DIR}/generated/include)
target_link_libraries(p3dx_app_common INTERFACE CLI11::CLI11)

foreach(app p3plan p3dxd p3spy p3report p3dx-emu p3cmd p3view)
  add_subdirectory(${app})
endforeach()
