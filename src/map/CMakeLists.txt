p3dx_add_library(map SOURCES occupancy_grid.cpp map_io.cpp config_space.cpp
                 PUBLIC_DEPS p3dx::geometry Eigen3::Eigen
                 PRIVATE_DEPS p3dx::io opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp)
