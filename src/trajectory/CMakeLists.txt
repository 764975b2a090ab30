p3dx_add_library(trajectory
                 SOURCES interpolation.cpp path_curve.cpp time_parameterization.cpp trajectory.cpp
                 PUBLIC_DEPS p3dx::geometry
                 PRIVATE_DEPS p3dx::io)
