# Float images, pyramids and the bilinear sampler the cost functions use.
add_library(pdlvo_image image.cc image_pyramid.cc)
target_link_libraries(pdlvo_image PUBLIC pdlvo_common Ceres::ceres ${OpenCV_LIBS} glog::glog)
target_include_directories(pdlvo_image SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
