p3dx_add_test(telemetry_messages_test SOURCES messages_test.cpp LIBS p3dx::telemetry TIMEOUT 60)
p3dx_add_test(telemetry_udpm_filter_test SOURCES udpm_filter_test.cpp LIBS p3dx::telemetry TIMEOUT 60)
p3dx_add_test(telemetry_hostile_messages_test SOURCES hostile_messages_test.cpp LIBS p3dx::telemetry
              TIMEOUT 60)
p3dx_add_test(telemetry_worker_test SOURCES telemetry_worker_test.cpp
              LIBS p3dx::telemetry p3dx_test_support
              TIMEOUT 60)
p3dx_add_test(telemetry_log_file_test SOURCES log_file_test.cpp LIBS p3dx::telemetry TIMEOUT 60)
p3dx_add_test(telemetry_lcm_publisher_test SOURCES lcm_publisher_test.cpp LIBS p3dx::telemetry
              TIMEOUT 60)

# A synthetic run published through the telemetry library, for the tool tests.
add_executable(p3dx_fake_run fake_run.cpp)
target_link_libraries(p3dx_fake_run PRIVATE p3dx::telemetry p3dx_warnings)

# The tools as a user runs them (subprocesses).
p3dx_add_test(telemetry_tools_test SOURCES tools_test.cpp LIBS p3dx::telemetry p3dx_test_support
              TIMEOUT 120)
add_dependencies(telemetry_tools_test p3spy p3report p3dx_fake_run)
p3dx_add_test(telemetry_tools_hostile_test SOURCES tools_hostile_test.cpp
              LIBS p3dx::telemetry p3dx_test_support
              TIMEOUT 300)
add_dependencies(telemetry_tools_hostile_test p3spy p3report)

# The real udpm transport between processes, inside a private network namespace (unshare -n).
p3dx_add_test(telemetry_udpm_netns_test SOURCES udpm_netns_test.cpp
              LIBS p3dx::telemetry p3dx_test_support TIMEOUT 120)
add_dependencies(telemetry_udpm_netns_test p3spy p3report p3dx_fake_run)

p3dx_add_test(telemetry_channel_table_test SOURCES channel_table_test.cpp LIBS p3dx::telemetry
              TIMEOUT 60)
