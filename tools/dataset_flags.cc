#include "dataset_flags.h"

#include <gflags/gflags.h>

#include <cstdio>
#include <vector>

#include "common/errors.h"
#include "io/open_dataset.h"
#include "tool_common.h"

DEFINE_string(format, "auto",
              "Dataset format: auto (recognised by its layout), pdlvo, kitti (a KITTI raw drive\n"
              "folder), nclt (an NCLT session folder) or ford (a Ford Campus sequence folder).");
DEFINE_string(calib_dir, "",
              "Calibration folder. kitti: calib_cam_to_cam.txt, calib_velo_to_cam.txt (and\n"
              "calib_imu_to_velo.txt for oxts/), default the drive folder, else its parent; nclt:\n"
              "U2D_Cam<k>_*.txt, K_cam<k>.csv, x_lb3_c<k>.csv, default <session>/cam_params, else\n"
              "<session>/../cam_params; ford: x_lb3_c<n>.csv (and ford_intrinsics.txt), default the\n"
              "sequence folder, else its parent, else ../shared/data/calibration (the published\n"
              "Ford extrinsics ford_x_lb3_c<n>.csv beside the project).");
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

DEFINE_string(ford_cameras, "0,1,2,3,4",
              "ford: the Ladybug3 cameras IMAGES/Cam<k> to use (0..5; 5 looks up), in rig order.");
DEFINE_string(ford_calibration, "",
              "ford: the x_lb3_c<n>.csv number of each camera; empty = k + 1 (Ford's PARAM(k+1) is\n"
              "Cam<k>). The paper's code pairs Cam<n> with x_lb3_c<n>: --ford_cameras=1,2,3,4,5\n"
              "--ford_calibration=1,2,3,4,5.");
DEFINE_string(ford_intrinsics, "",
              "ford: intrinsics file, one line 'k width height fx fy cx cy' per camera (Ford's\n"
              "PARAM(k+1).K is for 1616x1232); default ford_intrinsics.txt in the calibration folder.");
DEFINE_string(ford_undistortion_dir, "",
              "ford: folder with U2D_Cam<k>_<W>X<H>.txt undistortion maps (NCLT's format, as the\n"
              "paper's code uses); empty = the images are used as recorded.");
DEFINE_bool(ford_double_rows, true,
            "ford: the PPMs have half the rows of the intrinsics (1616x616): double them (as the\n"
            "paper's code does) or, when false, keep them and halve the pinhole's rows.");
DEFINE_string(ford_scans, "auto",
              "ford: auto (SCANS/Scan%04d.mat when this build reads .mat, else pcd/%04d.pcd), pcd or mat.");
DEFINE_int32(ford_time_column, 3, "ford: the Timestamp.log column (2..4) that holds the time, microseconds.");
DEFINE_double(ford_time_offset, -0.085,
              "ford: seconds added to Timestamp.log's times (Ford's scripts take the camera time as\n"
              "the logged time minus 85 ms).");
DEFINE_string(ford_x_vehicle_lidar, "2.4,-0.01,-2.3,3.141592653589793,0,1.5707963267948966",
              "ford: the LiDAR's pose on the vehicle, x,y,z,roll,pitch,yaw (m, rad, SSC), for the\n"
              "ground truth of SCANS/*.mat (Ford's X_bl).");
DEFINE_int32(ford_first_scan, -1, "ford: the first scan number to use; -1 = from the start.");
DEFINE_int32(ford_last_scan, -1, "ford: the last scan number to use; -1 = to the end.");

namespace pdlvo::tools {

const char* DatasetFlagsSource() { return __FILE__; }

std::string GivenDatasetFlags() {
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  std::string given;
  for (const gflags::CommandLineFlagInfo& flag : flags)
    if (flag.filename == DatasetFlagsSource() && !flag.is_default) given += " --" + flag.name + "=" + flag.current_value;
  return given;
}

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
  options.ford.calib_dir = FLAGS_calib_dir;
  options.ford.default_calib_dir = PDLVO_SHARED_DIR "/data/calibration";
  options.ford.cameras = ParseIntList(FLAGS_ford_cameras, "ford_cameras");
  if (!FLAGS_ford_calibration.empty())
    options.ford.calibration = ParseIntList(FLAGS_ford_calibration, "ford_calibration");
  options.ford.intrinsics_file = FLAGS_ford_intrinsics;
  options.ford.undistortion_dir = FLAGS_ford_undistortion_dir;
  options.ford.double_rows = FLAGS_ford_double_rows;
  options.ford.scans = FLAGS_ford_scans;
  options.ford.timestamp_column = FLAGS_ford_time_column;
  options.ford.camera_time_offset = FLAGS_ford_time_offset;
  const std::vector<double> x_bl = ParseDoubleList(FLAGS_ford_x_vehicle_lidar, "ford_x_vehicle_lidar");
  if (x_bl.size() != 6) throw InputError("--ford_x_vehicle_lidar needs 6 numbers x,y,z,roll,pitch,yaw");
  for (int i = 0; i < 6; ++i) options.ford.x_vehicle_lidar[i] = x_bl[i];
  options.ford.first_scan = FLAGS_ford_first_scan;
  options.ford.last_scan = FLAGS_ford_last_scan;
  return OpenDataset(dir, ParseDatasetFormat(FLAGS_format), options);
}

void ReportDataset(const Dataset& dataset, const std::string& tool) {
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), dataset.Description().c_str());
  for (const std::string& warning : dataset.Warnings())
    std::fprintf(stderr, "%s: warning: %s\n", tool.c_str(), warning.c_str());
}

}  // namespace pdlvo::tools
