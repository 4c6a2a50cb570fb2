# Benchmarks: built by default, never run by ctest. Run them by hand (README).
add_executable(pdlvo_bench_factors bench_factors.cc)
target_link_libraries(pdlvo_bench_factors PRIVATE pdlvo_factors benchmark::benchmark)
