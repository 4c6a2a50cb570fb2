# The LiDAR-only reference odometry (PCL registration), independent of the
# visual pipeline.
add_library(pdlvo_lidar_reference lidar_odometry.cc)
target_link_libraries(pdlvo_lidar_reference PUBLIC pdlvo_io)
# GCC 12 reports a false -Warray-bounds inside Eigen::umeyama<float> (an SSE
# load of a 3-float vector), instantiated by PCL's registration headers.
set_source_files_properties(lidar_odometry.cc PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
