p3dx_add_app(p3dxd SOURCES main.cpp LIBS p3dx::daemon p3dx::io CLI11::CLI11 spdlog::spdlog Threads::Threads)
