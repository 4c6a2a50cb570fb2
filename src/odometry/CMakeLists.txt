add_library(pdlvo_odometry
  frontend/lidar_projection.cc
  frontend/point_selector.cc
  frontend/footprint_depth.cc
  frontend/depth_evaluation.cc
  keyframe_decision.cc
  mapper.cc
  odometry.cc
  odometry_config.cc
  frame_read_ahead.cc
  frame_pair_tracking.cc
  time_offset_search.cc
  run_session.cc
  keyframe_map.cc
  trajectory_evaluation.cc
  trajectory_plot.cc
)
target_include_directories(pdlvo_odometry PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pdlvo_odometry PUBLIC pdlvo_problems pdlvo_io pdlvo_evaluation Threads::Threads)
