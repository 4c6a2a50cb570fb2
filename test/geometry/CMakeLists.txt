pdlvo_add_gtest(test_se3 SOURCES test_se3.cc LIBS pdlvo_geometry)
pdlvo_add_gtest(test_pose_manifold SOURCES test_pose_manifold.cc LIBS pdlvo_geometry)
pdlvo_add_gtest(test_xyz_rpy_pose SOURCES test_xyz_rpy_pose.cc LIBS pdlvo_geometry)
