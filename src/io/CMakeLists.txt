# Bounded, non-blocking file reading, atomic, checked file writing, and one YAML document from a
# text, for every program.
p3dx_add_library(io SOURCES files.cpp yaml_document.cpp memory.cpp PUBLIC_DEPS yaml-cpp)
