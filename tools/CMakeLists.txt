add_library(pdlvo_tool_common STATIC tool_common.cc)
target_link_libraries(pdlvo_tool_common PUBLIC pdlvo_io pdlvo_evaluation gflags)

# Only for the tools that open sequences: it defines --format and the readers' flags.
add_library(pdlvo_dataset_flags STATIC dataset_flags.cc)
target_link_libraries(pdlvo_dataset_flags PUBLIC pdlvo_tool_common)
# The Ford reader's last place to look for its extrinsics: the published ones in
# ../shared/data/calibration (ford_x_lb3_c<n>.csv), read from there, never copied.
target_compile_definitions(pdlvo_dataset_flags PRIVATE PDLVO_SHARED_DIR="${PDLVO_SHARED_DIR}")

add_executable(pdlvo_eval pdlvo_eval.cc)
target_link_libraries(pdlvo_eval PRIVATE pdlvo_tool_common)

add_executable(pdlvo_import_rig pdlvo_import_rig.cc)
target_link_libraries(pdlvo_import_rig PRIVATE pdlvo_tool_common)

add_executable(pdlvo_synth pdlvo_synth.cc)
target_link_libraries(pdlvo_synth PRIVATE pdlvo_tool_common pdlvo_synthetic)

add_executable(pdlvo_associate pdlvo_associate.cc)
target_link_libraries(pdlvo_associate PRIVATE pdlvo_dataset_flags pdlvo_odometry)

add_executable(pdlvo_track pdlvo_track.cc)
target_link_libraries(pdlvo_track PRIVATE pdlvo_dataset_flags pdlvo_odometry pdlvo_problems)

add_executable(pdlvo_ba pdlvo_ba.cc)
target_link_libraries(pdlvo_ba PRIVATE pdlvo_dataset_flags pdlvo_odometry pdlvo_problems)

add_executable(pdlvo_run pdlvo_run.cc)
target_link_libraries(pdlvo_run PRIVATE pdlvo_dataset_flags pdlvo_odometry pdlvo_synthetic)
target_compile_definitions(pdlvo_run PRIVATE PDLVO_DATA_DIR="${PDLVO_DATA_DIR}")

add_executable(pdlvo_lidar_odometry pdlvo_lidar_odometry.cc)
target_link_libraries(pdlvo_lidar_odometry PRIVATE pdlvo_dataset_flags pdlvo_lidar_reference pdlvo_odometry)

add_executable(pdlvo_time_offsets pdlvo_time_offsets.cc)
target_link_libraries(pdlvo_time_offsets PRIVATE pdlvo_dataset_flags pdlvo_odometry)
