# Errors, whole files, numbers and YAML maps read strictly, JSON out.
add_library(pdlvo_common read_file.cc parse_number.cc yaml_util.cc)
target_include_directories(pdlvo_common PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pdlvo_common PUBLIC yaml-cpp)
