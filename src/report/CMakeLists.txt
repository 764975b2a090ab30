# Pictures for people: the figures of a run (p3report) and the picture of a plan (p3plan).
p3dx_add_library(report SOURCES plot.cpp run_record.cpp run_figures.cpp mission_render.cpp
                 PUBLIC_DEPS p3dx::telemetry p3dx::mission p3dx::planning p3dx::map
                             opencv_core
                 PRIVATE_DEPS p3dx::io p3dx::image opencv_imgproc)
