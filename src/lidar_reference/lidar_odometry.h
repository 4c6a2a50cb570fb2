#pragma once
// A LiDAR-only odometry, independent of the visual pipeline, to serve as a
// reference where a sequence has no ground truth: every scan (range-cropped,
// voxel-filtered, in the body frame) is registered to a local map made of the
// last N keyframe scans in the world frame, starting from a constant-velocity
// guess, then again without the returns that moved since the last keyframe
// (reject_moving). Registration is PCL's GICP (default) or NDT. The world
// frame is the body frame of the first scan, as for the visual odometry.
//
// PCL stays behind this interface (its types appear only in the .cc).
#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace pdlvo {

struct LidarScan;

enum class RegistrationMethod { kGicp, kNdt };

// "gicp" or "ndt"; anything else raises InputError naming `flag`.
RegistrationMethod ParseRegistrationMethod(const std::string& name, const std::string& flag);

struct LidarOdometryOptions {
  RegistrationMethod method = RegistrationMethod::kGicp;
  // Voxel leaf of the registered scans: the map's. Coarser, the few surfaces
  // across the direction of travel that fix the motion along it thin out,
  // and the constant-velocity guess stands where the road and the walls
  // alone leave that motion free (KITTI drive, docs/datasets.md: 0.5 m ended
  // 4.7 cm from the visual odometry, 0.25 m 2.5 cm).
  double voxel_m = 0.25;
  double map_voxel_m = 0.25;      // voxel leaf of the local map (finer: better surface covariances)
  int map_keyframes = 10;         // the local map holds this many keyframe scans
  double keyframe_m = 1.0;        // a new keyframe after this much translation ...
  double keyframe_deg = 10.0;     // ... or this much rotation since the last one
  double min_range_m = 2.5;       // drops returns from the vehicle itself
  double max_range_m = 100.0;
  double max_correspondence_m = 2.0;  // GICP: farthest point pair it uses
  int covariance_neighbours = 20;     // GICP: neighbours of a point's surface covariance
  double ndt_resolution_m = 1.0;      // NDT: cell size
  int max_iterations = 40;
  // Moving returns (traffic): a scan is registered once, then again with only
  // the voxels whose first return the last keyframe's scan confirms at that
  // first estimate (a return of it within max(static_tolerance_m,
  // static_tolerance_per_m * range)); only those enter the map.
  bool reject_moving = true;
  double static_tolerance_m = 0.1;
  double static_tolerance_per_m = 0.01;
};

// Raises InputError (naming the option) on a non-positive size, count or range.
void CheckLidarOdometryOptions(const LidarOdometryOptions& options);

struct LidarFrameResult {
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();
  bool converged = true;   // the registration reported convergence (the first scan: true)
  double fitness = 0.0;    // mean squared distance (m^2) of the registered scan to the map
  bool keyframe = false;   // the scan joined the local map
  int scan_points = 0;     // after cropping and voxel filtering
  int registered_points = 0;  // of those, registered (with reject_moving: the static ones)
  int map_points = 0;      // of the local map it was registered to
};

class LidarOdometry {
 public:
  LidarOdometry(const Eigen::Isometry3d& T_body_lidar, const LidarOdometryOptions& options);
  ~LidarOdometry();
  LidarOdometry(const LidarOdometry&) = delete;
  LidarOdometry& operator=(const LidarOdometry&) = delete;

  // Registers the next scan (in the LiDAR frame) of the frame at `timestamp`
  // (seconds). A scan with per-point times is first deskewed along the
  // constant velocity of the last two poses. Raises InputError when the scan
  // keeps fewer than kMinScanPoints points after filtering.
  LidarFrameResult Process(const LidarScan& scan, double timestamp);

  // A frame without a scan: the constant-velocity prediction, which the
  // motion then goes on from (before the first scan: the origin, not kept).
  LidarFrameResult Predict(double timestamp);

  static constexpr int kMinScanPoints = 100;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pdlvo
