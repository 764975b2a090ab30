p3dx_add_app(p3cmd SOURCES main.cpp LIBS p3dx::telemetry p3dx::auth p3dx::mission CLI11::CLI11)
