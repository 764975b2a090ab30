# A project outside p3dx that uses it as a user would: find_package, one component, one target.
cmake_minimum_required(VERSION 3.16)
project(p3dx_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(p3dx 0.1 REQUIRED COMPONENTS planning)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE p3dx::planning)
