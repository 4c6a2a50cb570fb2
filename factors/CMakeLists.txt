add_library(pdlvo_factors
  loss_factory.cc
  marginalization_prior.cc
)
target_include_directories(pdlvo_factors PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pdlvo_factors PUBLIC pdlvo_camera Ceres::ceres)
