p3dx_add_test(io_files_test SOURCES files_test.cpp LIBS p3dx::io TIMEOUT 30)
