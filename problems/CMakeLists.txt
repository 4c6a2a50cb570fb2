add_library(pdlvo_problems
  brightness.cc
  photometric_blocks.cc
  tracking_problem.cc
  window_ba.cc
)
target_include_directories(pdlvo_problems PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pdlvo_problems PUBLIC pdlvo_factors pdlvo_camera)
