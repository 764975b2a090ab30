p3dx_add_app(p3report SOURCES main.cpp LIBS p3dx::report CLI11::CLI11)
