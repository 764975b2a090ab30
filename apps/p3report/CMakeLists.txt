p3dx_add_app(p3report SOURCES main.cpp plot.cpp
             LIBS p3dx::telemetry opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp CLI11::CLI11)
