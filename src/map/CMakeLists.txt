p3dx_add_library(map SOURCES occupancy_grid.cpp map_io.cpp config_space.cpp distance_transform.cpp
                 PUBLIC_DEPS p3dx::geometry p3dx::io Eigen3::Eigen
                 PRIVATE_DEPS p3dx::image yaml-cpp)
# The configuration space's row loops, the map loader's classification and the distance
# transform's column passes are written for the vectorizer; -O2's "very cheap" cost model
# (GCC 12) leaves loops of unknown length scalar.
set_source_files_properties(config_space.cpp map_io.cpp distance_transform.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>")
