# PNG decoding and encoding through libpng, for the map reader and the pictures.
p3dx_add_library(image SOURCES png.cpp PRIVATE_DEPS PNG::PNG)
