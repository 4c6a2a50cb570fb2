# SE(3), the pose manifold Ceres optimises on, stamped poses.
add_library(pdlvo_geometry se3.cc pose_manifold.cc xyz_rpy_pose.cc)
target_link_libraries(pdlvo_geometry PUBLIC pdlvo_common Eigen3::Eigen Ceres::ceres)
