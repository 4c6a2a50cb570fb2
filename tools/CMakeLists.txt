add_executable(pdlvo_eval pdlvo_eval.cc)
target_link_libraries(pdlvo_eval PRIVATE pdlvo_core gflags)
