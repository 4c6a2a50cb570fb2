#pragma once
// Reader of a KITTI raw drive, e.g. 2011_09_26/2011_09_26_drive_0001_sync:
//   image_0{0..3}/data/%010d.png     rectified images (any subset; colour -> gray)
//   image_0k/timestamps.txt          optional, "YYYY-MM-DD HH:MM:SS.nnnnnnnnn" per frame
//   velodyne_points/data/%010d.bin   float32 x y z reflectance, little-endian, Velodyne frame
//   velodyne_points/timestamps.txt   optional, used when the cameras have none
//   oxts/data/%010d.txt              optional GPS/IMU packets -> ground truth
//   calib_cam_to_cam.txt, calib_velo_to_cam.txt (and calib_imu_to_velo.txt
//   with oxts): in the calibration folder, by default the drive folder or its
//   parent (KITTI's date folder).
//
// Frames are the scans of velodyne_points/data; every camera must have the
// image of the same number. Times: the first rig camera's timestamps.txt, else
// velodyne_points/timestamps.txt, else 10 Hz (t = 0.1 * number, with a warning).
//
// Body frame = the Velodyne frame (x forward, y left, z up): the scans need no
// transform (T_body_lidar = identity) and the cameras' extrinsics are
// T_camk_velo (kitti_calibration.h). Ground truth: the OXTS pose of the IMU
// (kitti_oxts.h: the devkit's Mercator convention, relative to the first
// frame) moved to the Velodyne with calib_imu_to_velo.txt:
//   T_w_body(i) = T_velo_imu * T_imu0_imu_i * T_velo_imu^-1,  w = body of the first frame.
#include <string>
#include <vector>

#include "io/dataset.h"

namespace pdlvo {

struct KittiOptions {
  std::vector<int> cameras;  // KITTI camera numbers 0..3 in rig order; empty = every image_0k/data present
  std::string calib_dir;     // empty = the drive folder if it has calib_cam_to_cam.txt, else its parent
};

class KittiRawReader final : public Dataset {
 public:
  // Raises InputError naming the file or folder on anything missing or bad.
  KittiRawReader(const std::string& dir, const KittiOptions& options);

  const std::string& dir() const override { return dir_; }
  const Rig& rig() const override { return rig_; }
  const std::vector<FrameStamp>& stamps() const override { return stamps_; }
  const std::optional<Trajectory>& ground_truth() const override { return ground_truth_; }
  Frame ReadFrameTolerant(int i) const override;
  std::string Description() const override;
  std::vector<std::string> Warnings() const override { return warnings_; }

  // camera = rig index; number = the frame's file number.
  std::string ImagePath(int camera, int number) const;
  std::string ScanPath(int number) const;

 private:
  void ReadTimestamps();
  void ReadGroundTruth(const std::string& calib_dir);

  std::string dir_;
  std::vector<int> kitti_cameras_;  // KITTI number of each rig camera
  Rig rig_;
  std::vector<FrameStamp> stamps_;
  std::optional<Trajectory> ground_truth_;
  std::string time_source_;
  std::vector<std::string> warnings_;
};

// One KITTI Velodyne scan. Raises InputError naming the file when it is
// missing, not a whole number of 16-byte records, or holds a non-finite value.
LidarScan ReadKittiVelodyneBin(const std::string& path);

// The same from the bytes of a scan file held in memory; `path` only names it in
// error messages.
LidarScan ParseKittiVelodyneBin(const std::string& bytes, const std::string& path);

// "2011-09-26 13:02:25.964389445" -> seconds since 1970-01-01 00:00 of that
// clock time (KITTI writes local time; no time zone is applied). Raises
// InputError prefixed with `where` on anything else.
double ParseKittiTimestamp(const std::string& text, const std::string& where);

// Every line of a timestamps.txt; InputError naming the file and line on a
// malformed or decreasing time.
std::vector<double> ReadKittiTimestamps(const std::string& path);

}  // namespace pdlvo
