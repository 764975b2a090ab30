p3dx_add_library(sim SOURCES kinematics.cpp odometry_model.cpp world.cpp sonar_model.cpp
                 sim_robot.cpp simulator.cpp
                 PUBLIC_DEPS p3dx::robot p3dx::map)
