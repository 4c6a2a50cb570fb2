pdlvo_add_gtest(test_pdlvo_eval SOURCES test_pdlvo_eval.cc LIBS pdlvo_core)
add_dependencies(test_pdlvo_eval pdlvo_eval)
pdlvo_add_gtest(test_tool_common SOURCES test_tool_common.cc LIBS pdlvo_tool_common)
target_include_directories(test_tool_common PRIVATE ${CMAKE_SOURCE_DIR}/tools)
