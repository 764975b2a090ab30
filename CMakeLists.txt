cmake_minimum_required(VERSION 3.16)
project(p3dx VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(P3DX_WERROR "Treat warnings as errors" OFF)
option(P3DX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(P3DX_BUILD_TESTS "Build the tests" ON)
option(P3DX_BUILD_BENCH "Build the benchmarks" ON)
option(P3DX_FUZZ "Build the libFuzzer targets of fuzz/ (clang; everything instrumented, ASan + UBSan)" OFF)

# Warnings are set once, here, and every target links this.
add_library(p3dx_warnings INTERFACE)
target_compile_options(p3dx_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${P3DX_WERROR}>:-Werror>)
# In the export set only because the build tree's export keeps the libraries' (link-only)
# reference to it; it gives a consumer nothing.
install(TARGETS p3dx_warnings EXPORT p3dxTargets)
if(P3DX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(P3DX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "P3DX_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz)")
  endif()
  # Coverage instrumentation in every library the targets link, so the fuzzer sees their branches.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

include(cmake/P3dxHelpers.cmake)

# Modules in dependency order (docs/architecture.md).
foreach(module io image geometry map trajectory planning mission robot control avoidance
               localization sim arcos telemetry auth report daemon view)
  add_subdirectory(src/${module})
endforeach()
add_subdirectory(apps)
include(cmake/P3dxInstall.cmake)
if(P3DX_FUZZ)
  add_subdirectory(fuzz)
endif()

# test/support: what tests and benches share (the benches use its lap driver and publishers).
if(P3DX_BUILD_TESTS OR P3DX_BUILD_BENCH)
  find_package(GTest REQUIRED)
  add_subdirectory(test/support)
endif()
if(P3DX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(P3DX_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
