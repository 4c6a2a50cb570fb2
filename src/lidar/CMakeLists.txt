# LiDAR scans (PCL point clouds), PCD files, deskewing along the motion.
add_library(pdlvo_lidar lidar_deskew.cc lidar_scan_io.cc)
target_link_libraries(pdlvo_lidar PUBLIC pdlvo_camera ${PCL_LIBRARIES})
target_include_directories(pdlvo_lidar SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(pdlvo_lidar PUBLIC ${PCL_DEFINITIONS})
