p3dx_add_test(image_test SOURCES png_test.cpp LIBS p3dx::image)
