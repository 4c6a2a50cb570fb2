pdlvo_add_gtest(test_pinhole_camera SOURCES test_pinhole_camera.cc LIBS pdlvo_camera)
pdlvo_add_gtest(test_rig SOURCES test_rig.cc LIBS pdlvo_io)
