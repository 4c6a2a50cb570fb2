add_library(pdlvo_synthetic
  scene.cc
  motion.cc
  path_index.cc
  world.cc
  camera_simulator.cc
  scenario.cc
  synthesizer.cc
  texture.cc
  lidar_simulator.cc
  nclt_writer.cc
)
target_include_directories(pdlvo_synthetic PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pdlvo_synthetic PUBLIC pdlvo_io)
