# Benchmarks: built by default, never run by ctest. Run them by hand (docs/measurements.md).
add_executable(pdlvo_bench_factors bench_factors.cc)
target_link_libraries(pdlvo_bench_factors PRIVATE pdlvo_factors benchmark::benchmark)

add_executable(pdlvo_bench_tracking bench_tracking.cc)
target_link_libraries(pdlvo_bench_tracking PRIVATE pdlvo_problems pdlvo_odometry pdlvo_synthetic benchmark::benchmark)
target_compile_definitions(pdlvo_bench_tracking PRIVATE PDLVO_DATA_DIR="${PDLVO_DATA_DIR}")

add_executable(pdlvo_bench_ba bench_ba.cc)
target_link_libraries(pdlvo_bench_ba PRIVATE pdlvo_problems pdlvo_odometry pdlvo_synthetic benchmark::benchmark)
target_compile_definitions(pdlvo_bench_ba PRIVATE PDLVO_DATA_DIR="${PDLVO_DATA_DIR}")

add_executable(pdlvo_bench_rig_scaling bench_rig_scaling.cc)
target_link_libraries(pdlvo_bench_rig_scaling PRIVATE pdlvo_problems pdlvo_odometry pdlvo_synthetic benchmark::benchmark)
target_compile_definitions(pdlvo_bench_rig_scaling PRIVATE PDLVO_DATA_DIR="${PDLVO_DATA_DIR}")

add_executable(pdlvo_bench_read bench_read.cc)
target_link_libraries(pdlvo_bench_read PRIVATE pdlvo_io pdlvo_synthetic benchmark::benchmark)
target_compile_definitions(pdlvo_bench_read PRIVATE PDLVO_DATA_DIR="${PDLVO_DATA_DIR}")

add_executable(pdlvo_bench_keyframe bench_keyframe.cc)
target_link_libraries(pdlvo_bench_keyframe PRIVATE pdlvo_problems pdlvo_odometry pdlvo_synthetic benchmark::benchmark)
target_compile_definitions(pdlvo_bench_keyframe PRIVATE PDLVO_DATA_DIR="${PDLVO_DATA_DIR}")
