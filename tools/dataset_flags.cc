#include "dataset_flags.h"

#include <gflags/gflags.h>

#include <cstdio>

#include "core/open_dataset.h"
#include "tool_common.h"

DEFINE_string(format, "auto",
              "Dataset format: auto (recognised by its layout), pdlvo, kitti (a KITTI raw drive\n"
              "folder) or nclt (an NCLT session folder).");
DEFINE_string(calib_dir, "",
              "Calibration folder. kitti: calib_cam_to_cam.txt, calib_velo_to_cam.txt (and\n"
              "calib_imu_to_velo.txt for oxts/), default the drive folder, else its parent; nclt:\n"
              "U2D_Cam<k>_*.txt, K_cam<k>.csv, x_lb3_c<k>.csv, default <session>/cam_params, else\n"
              "<session>/../cam_params.");
DEFINE_string(kitti_cameras, "all",
              "kitti: the cameras to use, e.g. 2 or 0,1 (KITTI numbers 0..3); all = every\n"
              "image_0k/data folder present.");

DEFINE_string(nclt_cameras, "1,2,3,4,5", "nclt: the Ladybug3 cameras to use (0..5; 0 looks up), in rig order.");
DEFINE_int32(nclt_downscale, 2, "nclt: 2 halves the images (1616x1232 -> 808x616) by 2x2 averaging, 1 keeps them.");
DEFINE_bool(nclt_upright, true, "nclt: rotate the images upright, as data/rigs/nclt_ladybug3_ds2.yaml sees them.");
DEFINE_int64(start_utime, 0, "nclt: the first scan utime (microseconds) to use; 0 = from the start.");
DEFINE_int64(end_utime, 0, "nclt: the last scan utime to use; 0 = to the end.");
DEFINE_string(nclt_groundtruth, "",
              "nclt: ground-truth file; default <session>/groundtruth_<session>.csv when present.");

namespace pdlvo::tools {

const char* DatasetFlagsSource() { return __FILE__; }

std::unique_ptr<Dataset> OpenDatasetFromFlags(const std::string& dir) {
  DatasetOptions options;
  options.kitti.calib_dir = FLAGS_calib_dir;
  if (FLAGS_kitti_cameras != "all") options.kitti.cameras = ParseIntList(FLAGS_kitti_cameras, "kitti_cameras");
  options.nclt.calib_dir = FLAGS_calib_dir;
  options.nclt.cameras = ParseIntList(FLAGS_nclt_cameras, "nclt_cameras");
  options.nclt.downscale = FLAGS_nclt_downscale;
  options.nclt.upright = FLAGS_nclt_upright;
  options.nclt.start_utime = FLAGS_start_utime;
  options.nclt.end_utime = FLAGS_end_utime;
  options.nclt.ground_truth_file = FLAGS_nclt_groundtruth;
  return OpenDataset(dir, ParseDatasetFormat(FLAGS_format), options);
}

void ReportDataset(const Dataset& dataset, const std::string& tool) {
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), dataset.Description().c_str());
  for (const std::string& warning : dataset.Warnings())
    std::fprintf(stderr, "%s: warning: %s\n", tool.c_str(), warning.c_str());
}

}  // namespace pdlvo::tools
