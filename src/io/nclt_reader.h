#pragma once
// Reader of an NCLT session, e.g. 2012-01-08/:
//   lb3/Cam<k>/<utime>.tiff           raw Ladybug3 images (gray or colour; -> gray)
//   velodyne_sync/<utime>.bin         the scan taken with those images, in the body frame
//   groundtruth_<session>.csv         optional (or NcltOptions::ground_truth_file)
// and the calibration folder (by default <session>/cam_params, else
// <session>/../cam_params, which is where pdlvo_synth --format=nclt puts it)
// with U2D_Cam<k>_<W>X<H>.txt, K_cam<k>.csv, x_lb3_c<k>.csv (nclt_calibration.h).
//
// Frames: the velodyne_sync scans (within the utime window) for which every
// chosen camera has an image of the same utime; the others are skipped with a
// warning. A frame's index is its position among all the session's scans, its
// time utime / 1e6 s (seconds since 1970, as NCLT users convert them).
//
// Body frame: NCLT's (x forward, y right, z down); velodyne_sync is already in
// it (T_body_lidar = identity). Camera k's extrinsic: T_body_cam = T_body_lb3 *
// T_lb3_c (* the upright rotation). Images: undistorted, halved, rotated
// upright as the options say (nclt_calibration.h); rig camera names lb3_cam<k>.
//
// Ground truth: NCLT's poses (nclt_ground_truth.h) interpolated to the frame
// times (linear in translation, slerp in rotation), re-expressed relative to
// the first frame (w = body of the first frame). Frames outside the ground
// truth's time span are skipped with a warning.
//
// velodyne_sync records, 8 bytes little-endian: uint16 x, y, z, uint8
// intensity, uint8 laser_id; metres = raw * 0.005 - 100 (NCLT's
// read_vel_sync.py). Intensity is given as raw / 255 (0..1, as our simulator's);
// the laser id is dropped; there are no per-point times.
#include <cstdint>
#include <string>
#include <vector>

#include "io/dataset.h"
#include "io/nclt_calibration.h"

namespace pdlvo {

struct NcltOptions {
  std::string calib_dir;                       // empty = <session>/cam_params, else <session>/../cam_params
  std::vector<int> cameras = {1, 2, 3, 4, 5};  // Ladybug3 camera numbers (0 looks up), in rig order
  int downscale = 2;                           // 1 or 2 (2: 1616x1232 -> 808x616, as the shipped NCLT rig)
  bool upright = true;                         // rotate the images upright (616x808 with downscale 2)
  std::int64_t start_utime = 0;                // first scan utime to use; 0 = from the start
  std::int64_t end_utime = 0;                  // last scan utime to use; 0 = to the end
  std::string ground_truth_file;               // empty = <session>/groundtruth_<session>.csv when present
};

class NcltReader final : public Dataset {
 public:
  // Reads the calibration, the undistortion maps (1.1 s per camera for a
  // 1616x1232 map, a 61 MB file, on this machine), lists the frames and
  // interpolates the ground truth.
  // Raises InputError naming the file or folder on anything missing or bad.
  NcltReader(const std::string& dir, const NcltOptions& options);

  const std::string& dir() const override { return dir_; }
  const Rig& rig() const override { return rig_; }
  const std::vector<FrameStamp>& stamps() const override { return stamps_; }
  const std::optional<Trajectory>& ground_truth() const override { return ground_truth_; }
  Frame ReadFrameTolerant(int i) const override;
  std::string Description() const override;
  std::vector<std::string> Warnings() const override { return warnings_; }

  const std::vector<std::int64_t>& utimes() const { return utimes_; }
  // camera = rig index.
  std::string ImagePath(int camera, std::int64_t utime) const;
  std::string ScanPath(std::int64_t utime) const;

 private:
  void ReadCalibration(const std::string& calib_dir);
  void ListFrames();
  void ReadGroundTruth(const std::string& path);

  std::string dir_;
  NcltOptions options_;
  Rig rig_;
  std::vector<NcltUndistortionMap> maps_;  // per rig camera
  std::vector<FrameStamp> stamps_;
  std::vector<std::int64_t> utimes_;
  std::optional<Trajectory> ground_truth_;
  std::string ground_truth_source_;
  std::vector<std::string> warnings_;
};

// One velodyne_sync scan. Raises InputError naming the file when it is
// missing or not a whole number of 8-byte records.
LidarScan ReadNcltVelodyneSync(const std::string& path);

// The same from the bytes of a scan file held in memory; `path` only names it in
// error messages.
LidarScan ParseNcltVelodyneSync(const std::string& bytes, const std::string& path);

}  // namespace pdlvo
