pdlvo_add_gtest(test_image SOURCES test_image.cc LIBS pdlvo_camera)
