p3dx_add_test(io_files_test SOURCES files_test.cpp LIBS p3dx::io TIMEOUT 30)
p3dx_add_test(io_yaml_document_test SOURCES yaml_document_test.cpp LIBS p3dx::io TIMEOUT 30)
p3dx_add_test(io_memory_test SOURCES memory_test.cpp LIBS p3dx::io TIMEOUT 30)
