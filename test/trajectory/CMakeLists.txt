p3dx_add_test(trajectory_test
              SOURCES interpolation_test.cpp time_parameterization_test.cpp trajectory_csv_test.cpp
              LIBS p3dx::trajectory)
p3dx_add_test(trajectory_sample_cap_test SOURCES sample_cap_test.cpp LIBS p3dx::trajectory
              TIMEOUT 60)
