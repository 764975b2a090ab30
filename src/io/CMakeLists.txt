# Bounded, non-blocking file reading and atomic, checked file writing for every program.
p3dx_add_library(io SOURCES files.cpp)
