# Datasets and file formats: the pdlvo sequence, KITTI raw, NCLT, Ford Campus,
# trajectories (TUM, KITTI), rig imports (Kalibr, ncamera).
add_library(pdlvo_io
  dataset.cc
  sequence.cc
  open_dataset.cc
  kitti_calibration.cc
  kitti_oxts.cc
  kitti_raw_reader.cc
  nclt_calibration.cc
  nclt_ground_truth.cc
  nclt_reader.cc
  ford_calibration.cc
  ford_scan_mat.cc
  ford_reader.cc
  trajectory_io.cc
  kalibr_import.cc
  ncamera_import.cc
)
target_link_libraries(pdlvo_io PUBLIC pdlvo_lidar pdlvo_camera)
if(MATIO_FOUND)
  target_link_libraries(pdlvo_io PRIVATE PkgConfig::MATIO)
  # Only the .mat reader needs it; FordMatSupported() tells everyone else.
  set_source_files_properties(ford_scan_mat.cc PROPERTIES COMPILE_DEFINITIONS PDLVO_HAVE_MATIO)
endif()
