p3dx_add_test(sim_test
              SOURCES kinematics_test.cpp world_test.cpp sonar_model_test.cpp sim_robot_test.cpp
                      odometry_drift_test.cpp simulator_test.cpp
                      odometry_model_test.cpp
              LIBS p3dx::sim p3dx::mission p3dx_test_support)
