# libFuzzer targets, one per parser (PDLVO_FUZZ=ON with clang++). Each feeds
# the fuzzer's bytes to a parser and lets any exception other than InputError
# escape, so that libFuzzer reports it together with crashes, leaks and hangs.
# Run them with scripts/run_fuzzers.sh; seed corpora are in corpus/<target>/.

# pdlvo_add_fuzzer(<name> LIBS <targets...>): fuzz/<name>.cc -> build-fuzz/fuzz/<name>
function(pdlvo_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

pdlvo_add_fuzzer(fuzz_rig_yaml LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_frames_csv LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_pcd LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_kitti_velodyne_bin LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_nclt_velodyne_sync LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_tum_trajectory LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_kitti_trajectory LIBS pdlvo_io)
pdlvo_add_fuzzer(fuzz_scenario_yaml LIBS pdlvo_synthetic)
# The rig a scenario names is read relative to the shipped scenarios' folder.
target_compile_definitions(fuzz_scenario_yaml PRIVATE PDLVO_SCENARIO_DIR="${PDLVO_DATA_DIR}/scenarios")
pdlvo_add_fuzzer(fuzz_odometry_config LIBS pdlvo_odometry)
