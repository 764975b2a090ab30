p3dx_add_library(geometry SOURCES pose2.cpp polyline.cpp PUBLIC_DEPS Eigen3::Eigen)
