# pdlvo_add_gtest(<name> SOURCES <files...> LIBS <targets...>)
function(pdlvo_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/test)
  target_compile_definitions(${name} PRIVATE
    PDLVO_SHARED_DIR="${PDLVO_SHARED_DIR}"
    PDLVO_DATA_DIR="${PDLVO_DATA_DIR}"
    PDLVO_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_bin)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(image)
add_subdirectory(camera)
add_subdirectory(io)
add_subdirectory(evaluation)
add_subdirectory(factors)
add_subdirectory(problems)
add_subdirectory(synthetic)
add_subdirectory(odometry)
add_subdirectory(lidar_reference)
add_subdirectory(tools)
add_subdirectory(fuzz)

# The PandaSet converter (scripts/pandaset_to_pdlvo.py), tested in Python when an interpreter is found.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME pandaset_to_pdlvo_py
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/test/python/test_pandaset_to_pdlvo.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pandaset_to_pdlvo_py PROPERTIES ENVIRONMENT "PDLVO_SHARED_DIR=${PDLVO_SHARED_DIR}" TIMEOUT 300)
  # The converted sequence tracked by pdlvo_run.
  add_test(NAME pandaset_tracking_py
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/test/python/test_pandaset_tracking.py $<TARGET_FILE:pdlvo_run>
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pandaset_tracking_py PROPERTIES ENVIRONMENT "PDLVO_SHARED_DIR=${PDLVO_SHARED_DIR}" TIMEOUT 300)
endif()
