p3dx_add_test(auth_command_auth_test SOURCES command_auth_test.cpp
              LIBS p3dx::auth p3dx::telemetry p3dx_test_support TIMEOUT 60)
