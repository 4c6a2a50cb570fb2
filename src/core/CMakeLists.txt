add_library(pdlvo_core
  se3.cc
  pose_manifold.cc
  pinhole_camera.cc
  rig.cc
  ncamera_import.cc
  kalibr_import.cc
  undistortion.cc
  yaml_util.cc
  file_bytes.cc
  image.cc
  image_pyramid.cc
  lidar_deskew.cc
  lidar_scan_io.cc
  sequence.cc
  dataset.cc
  number_text.cc
  open_dataset.cc
  kitti_calibration.cc
  kitti_oxts.cc
  kitti_raw_reader.cc
  nclt_calibration.cc
  nclt_ground_truth.cc
  nclt_reader.cc
  ford_calibration.cc
  ford_scan_mat.cc
  ford_reader.cc
  trajectory_io.cc
  trajectory_association.cc
  umeyama.cc
  trajectory_metrics.cc
  ssc_pose.cc
)
target_include_directories(pdlvo_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pdlvo_core
  PUBLIC Eigen3::Eigen Ceres::ceres ${OpenCV_LIBS}
  PUBLIC yaml-cpp ${PCL_LIBRARIES} glog::glog)
target_include_directories(pdlvo_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_include_directories(pdlvo_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(pdlvo_core PUBLIC ${PCL_DEFINITIONS})
if(MATIO_FOUND)
  target_link_libraries(pdlvo_core PRIVATE PkgConfig::MATIO)
  # Only the .mat reader needs it; FordMatSupported() tells everyone else.
  set_source_files_properties(ford_scan_mat.cc PROPERTIES COMPILE_DEFINITIONS PDLVO_HAVE_MATIO)
endif()
