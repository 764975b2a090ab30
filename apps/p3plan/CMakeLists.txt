p3dx_add_app(p3plan SOURCES main.cpp render.cpp
             LIBS p3dx::mission p3dx::planning p3dx::map p3dx::trajectory CLI11::CLI11
                  opencv_core opencv_imgproc opencv_imgcodecs)
