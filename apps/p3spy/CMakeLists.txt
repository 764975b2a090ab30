p3dx_add_app(p3spy SOURCES main.cpp LIBS p3dx::telemetry CLI11::CLI11)
