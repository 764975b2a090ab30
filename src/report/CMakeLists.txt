# Pictures for people: the figures of a run (p3report) and the picture of a plan (p3plan).
p3dx_add_library(report SOURCES plot.cpp run_record.cpp run_figures.cpp
                 PUBLIC_DEPS p3dx::telemetry p3dx::mission p3dx::planning p3dx::map
                             opencv_core
                 PRIVATE_DEPS p3dx::io p3dx::image opencv_imgproc)
# The picture of a plan without OpenCV at start: its drawing is a module loaded on first use
# (mission_draw.hpp).
p3dx_add_library(mission_render SOURCES mission_render.cpp
                 PUBLIC_DEPS p3dx::mission p3dx::planning p3dx::map
                 PRIVATE_DEPS p3dx::io p3dx::image)
p3dx_add_module(p3dx_report_mission_draw FOR p3dx_mission_render DEFINE P3DX_MISSION_DRAW
                SOURCES mission_draw.cpp LIBS opencv_core opencv_imgproc Eigen3::Eigen)
