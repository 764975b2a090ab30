# Bounded, non-blocking file reading, atomic, checked file writing, one YAML document from a
# text, and optional modules loaded on first use, for every program.
p3dx_add_library(io SOURCES files.cpp yaml_document.cpp memory.cpp module.cpp PUBLIC_DEPS yaml-cpp
                 PRIVATE_DEPS ${CMAKE_DL_LIBS})

