#include "dataset_flags.h"

#include <gflags/gflags.h>

#include <cstdio>

#include "core/open_dataset.h"
#include "tool_common.h"

DEFINE_string(format, "auto", "Dataset format: auto (recognised by its layout), pdlvo or kitti (KITTI raw drive).");
DEFINE_string(calib_dir, "", "kitti: folder of calib_cam_to_cam.txt, calib_velo_to_cam.txt (and calib_imu_to_velo.txt\n"
                             "for oxts/); default: the drive folder, else its parent.");
DEFINE_string(kitti_cameras, "all", "kitti: the cameras to use, e.g. 2 or 0,1 (KITTI numbers 0..3); all = every\n"
                                    "image_0k/data folder present.");

namespace pdlvo::tools {

const char* DatasetFlagsSource() { return __FILE__; }

std::unique_ptr<Dataset> OpenDatasetFromFlags(const std::string& dir, const std::string& tool) {
  DatasetOptions options;
  options.kitti.calib_dir = FLAGS_calib_dir;
  if (FLAGS_kitti_cameras != "all") options.kitti.cameras = ParseIntList(FLAGS_kitti_cameras, "kitti_cameras");
  std::unique_ptr<Dataset> dataset = OpenDataset(dir, ParseDatasetFormat(FLAGS_format), options);
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), dataset->Description().c_str());
  for (const std::string& warning : dataset->Warnings())
    std::fprintf(stderr, "%s: warning: %s\n", tool.c_str(), warning.c_str());
  return dataset;
}

}  // namespace pdlvo::tools
