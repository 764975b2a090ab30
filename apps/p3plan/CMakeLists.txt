p3dx_add_app(p3plan SOURCES main.cpp LIBS p3dx::mission_render p3dx::mission p3dx::planning p3dx::map
                                          p3dx::trajectory p3dx::io CLI11::CLI11)
