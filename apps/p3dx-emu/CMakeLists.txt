# --config reads the daemon's YAML (the daemon's config loader).
p3dx_add_app(p3dx-emu SOURCES main.cpp
             LIBS p3dx::arcos_sim p3dx::map p3dx::mission p3dx::daemon CLI11::CLI11
                  Threads::Threads)
