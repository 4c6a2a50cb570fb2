#include "lidar_reference/lidar_odometry.h"

#include <pcl/common/transforms.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/ndt.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "common/errors.h"
#include "geometry/se3.h"
#include "lidar/lidar_deskew.h"
#include "lidar/lidar_scan.h"

namespace pdlvo {
namespace {

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;
using Registration = pcl::Registration<Point, Point, float>;

constexpr double kRadiansPerDegree = M_PI / 180.0;

// The centroid of the points in each cubic voxel of side `leaf`, in the order
// the voxels are first met (deterministic). Unlike pcl::VoxelGrid it has no
// limit on the cloud's extent over the leaf size (voxel keys pack 21 bits per
// axis: +-1e6 voxels). With `first_points`, also each voxel's first point, a
// return that lies on the surface (a centroid need not).
Cloud::Ptr VoxelCentroids(const Cloud& cloud, double leaf, Cloud* first_points = nullptr) {
  struct Sum {
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
    int count = 0;
  };
  std::unordered_map<std::uint64_t, std::size_t> slot_of_voxel;
  std::vector<Sum> sums;
  for (const Point& p : cloud.points) {
    const Eigen::Vector3d xyz(p.x, p.y, p.z);
    std::uint64_t key = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const std::int64_t cell = static_cast<std::int64_t>(std::floor(xyz[axis] / leaf)) + (1 << 20);
      key = (key << 21) | (static_cast<std::uint64_t>(cell) & ((1u << 21) - 1));
    }
    const auto [it, inserted] = slot_of_voxel.emplace(key, sums.size());
    if (inserted) {
      sums.emplace_back();
      if (first_points != nullptr) first_points->push_back(p);
    }
    sums[it->second].xyz += xyz;
    ++sums[it->second].count;
  }
  auto out = std::make_shared<Cloud>();
  out->reserve(sums.size());
  for (const Sum& s : sums) {
    const Eigen::Vector3d c = s.xyz / s.count;
    out->push_back(Point(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())));
  }
  return out;
}

// Finite returns within [min_range, max_range] of the LiDAR, moved into the
// body frame.
Cloud CroppedBodyPoints(const LidarScan& scan, const Eigen::Isometry3d& T_body_lidar,
                        const LidarOdometryOptions& options) {
  Cloud body;
  body.reserve(scan.size());
  const Eigen::Isometry3f T = T_body_lidar.cast<float>();
  for (const pcl::PointXYZI& p : scan.points.points) {
    const Eigen::Vector3f v(p.x, p.y, p.z);
    if (!v.allFinite()) continue;
    const double range = v.norm();
    if (range < options.min_range_m || range > options.max_range_m) continue;
    const Eigen::Vector3f b = T * v;
    body.push_back(Point(b.x(), b.y(), b.z()));
  }
  return body;
}

// The voxels of a scan (body frame) whose first return the reference scan
// confirms: moved by `T_reference_current` (body to body), a return of the
// reference lies within max(static_tolerance_m, static_tolerance_per_m *
// range). What moved since the reference (traffic), or was not seen by it,
// fails.
Cloud::Ptr StaticVoxels(const Cloud& centroids, const Cloud& first_points, const Eigen::Isometry3d& T_reference_current,
                        const pcl::KdTreeFLANN<Point>& reference, const LidarOdometryOptions& options) {
  auto kept = std::make_shared<Cloud>();
  kept->reserve(centroids.size());
  const Eigen::Isometry3f T = T_reference_current.cast<float>();
  std::vector<int> index(1);
  std::vector<float> squared_distance(1);
  for (std::size_t i = 0; i < centroids.size(); ++i) {
    const Eigen::Vector3f q = T * first_points[i].getVector3fMap();
    const double tolerance =
        std::max(options.static_tolerance_m, options.static_tolerance_per_m * static_cast<double>(q.norm()));
    if (reference.nearestKSearch(Point(q.x(), q.y(), q.z()), 1, index, squared_distance) == 1 &&
        squared_distance[0] <= tolerance * tolerance)
      kept->push_back(centroids[i]);
  }
  return kept;
}

std::unique_ptr<Registration> MakeRegistration(const LidarOdometryOptions& options) {
  if (options.method == RegistrationMethod::kNdt) {
    auto ndt = std::make_unique<pcl::NormalDistributionsTransform<Point, Point>>();
    ndt->setResolution(static_cast<float>(options.ndt_resolution_m));
    ndt->setStepSize(0.1);
    ndt->setTransformationEpsilon(1e-3);
    ndt->setMaximumIterations(options.max_iterations);
    return ndt;
  }
  auto gicp = std::make_unique<pcl::GeneralizedIterativeClosestPoint<Point, Point>>();
  gicp->setMaxCorrespondenceDistance(options.max_correspondence_m);
  gicp->setMaximumIterations(options.max_iterations);
  gicp->setTransformationEpsilon(1e-6);
  gicp->setCorrespondenceRandomness(options.covariance_neighbours);
  return gicp;
}

}  // namespace

RegistrationMethod ParseRegistrationMethod(const std::string& name, const std::string& flag) {
  if (name == "gicp") return RegistrationMethod::kGicp;
  if (name == "ndt") return RegistrationMethod::kNdt;
  throw InputError(flag + " must be 'gicp' or 'ndt', got '" + name + "'");
}

void CheckLidarOdometryOptions(const LidarOdometryOptions& o) {
  const auto positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) throw InputError(std::string(name) + " must be positive");
  };
  positive(o.voxel_m, "voxel_m");
  positive(o.map_voxel_m, "map_voxel_m");
  positive(o.keyframe_m, "keyframe_m");
  positive(o.keyframe_deg, "keyframe_deg");
  positive(o.max_range_m, "max_range_m");
  positive(o.max_correspondence_m, "max_correspondence_m");
  positive(o.ndt_resolution_m, "ndt_resolution_m");
  positive(o.static_tolerance_m, "static_tolerance_m");
  if (!(o.static_tolerance_per_m >= 0.0) || !std::isfinite(o.static_tolerance_per_m))
    throw InputError("static_tolerance_per_m must be non-negative");
  if (!(o.min_range_m >= 0.0) || !(o.min_range_m < o.max_range_m))
    throw InputError("min_range_m must be within [0, max_range_m)");
  if (o.map_keyframes < 1) throw InputError("map_keyframes must be at least 1");
  if (o.covariance_neighbours < 3) throw InputError("covariance_neighbours must be at least 3");
  if (o.max_iterations < 1) throw InputError("max_iterations must be at least 1");
}

struct LidarOdometry::State {
  Eigen::Isometry3d T_body_lidar;
  LidarOdometryOptions options;
  std::unique_ptr<Registration> registration;
  std::deque<Cloud::Ptr> keyframe_scans;  // in the world frame, oldest first
  Cloud::Ptr map;                          // their union, voxel-filtered: the registration target
  Eigen::Isometry3d T_w_last_keyframe = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> poses;    // T_w_b of every scan so far
  std::vector<double> times;               // their timestamps
  // The last keyframe's scan (body frame, cropped, not voxel-filtered), which
  // tells moving returns from static ones, as a search tree (which holds the
  // cloud), and its pose.
  Eigen::Isometry3d reference_pose = Eigen::Isometry3d::Identity();
  pcl::KdTreeFLANN<Point> reference_tree;

  void AddKeyframe(const Cloud& scan_body, const Eigen::Isometry3d& T_w_b) {
    auto scan_world = std::make_shared<Cloud>();
    pcl::transformPointCloud(scan_body, *scan_world, T_w_b.matrix().cast<float>());
    keyframe_scans.push_back(scan_world);
    if (static_cast<int>(keyframe_scans.size()) > options.map_keyframes) keyframe_scans.pop_front();
    Cloud all;
    for (const Cloud::Ptr& scan : keyframe_scans) all += *scan;
    map = VoxelCentroids(all, options.map_voxel_m);
    registration->setInputTarget(map);
    T_w_last_keyframe = T_w_b;
  }

  bool IsNewKeyframe(const Eigen::Isometry3d& T_w_b) const {
    const Eigen::Isometry3d motion = T_w_last_keyframe.inverse() * T_w_b;
    return motion.translation().norm() > options.keyframe_m ||
           Eigen::AngleAxisd(motion.rotation()).angle() > options.keyframe_deg * kRadiansPerDegree;
  }

  // Registers `source` (body frame) to the map from `guess`; *T_w_b is the
  // result when the registration converged (true), else left as it is.
  bool Register(const Cloud::Ptr& source, const Eigen::Isometry3d& guess, Eigen::Isometry3d* T_w_b) {
    registration->setInputSource(source);
    Cloud aligned;
    registration->align(aligned, guess.matrix().cast<float>());
    if (!registration->hasConverged()) return false;
    const Eigen::Matrix4d M = registration->getFinalTransformation().cast<double>();
    *T_w_b = MakeIsometry(Eigen::Matrix3d(M.topLeftCorner<3, 3>()), M.topRightCorner<3, 1>());
    return true;
  }

  // A keyframe's scan is the one the next scans are checked against for
  // moving returns: the longer the baseline, the slower the traffic it
  // tells from the static world (a vehicle that stands still stays).
  void KeepReference(const Cloud::Ptr& cropped, const Eigen::Isometry3d& T_w_b, bool keyframe) {
    if (!options.reject_moving || !keyframe) return;
    reference_tree.setInputCloud(cropped);
    reference_pose = T_w_b;
  }

  void AddPose(const Eigen::Isometry3d& T_w_b, double timestamp) {
    poses.push_back(T_w_b);
    times.push_back(timestamp);
  }

  // The LiDAR's velocity over the last step (its frame, per second; zero
  // before two poses).
  Vector6d LastStepVelocity() const {
    const std::size_t n = poses.size();
    if (n < 2 || !(times[n - 1] > times[n - 2])) return Vector6d::Zero();
    const Eigen::Isometry3d step = (poses[n - 2] * T_body_lidar).inverse() * (poses[n - 1] * T_body_lidar);
    return SE3Log(step) / (times[n - 1] - times[n - 2]);
  }

  // The last motion repeated (identity motion while there is only one pose).
  Eigen::Isometry3d ConstantVelocityGuess() const {
    const Eigen::Isometry3d& last = poses.back();
    if (poses.size() < 2) return last;
    return last * (poses[poses.size() - 2].inverse() * last);
  }
};

LidarOdometry::LidarOdometry(const Eigen::Isometry3d& T_body_lidar, const LidarOdometryOptions& options)
    : state_(std::make_unique<State>()) {
  CheckLidarOdometryOptions(options);
  state_->T_body_lidar = T_body_lidar;
  state_->options = options;
  state_->registration = MakeRegistration(options);
}

LidarOdometry::~LidarOdometry() = default;

LidarFrameResult LidarOdometry::Process(const LidarScan& scan, double timestamp) {
  State& s = *state_;
  auto cropped = std::make_shared<Cloud>(
      CroppedBodyPoints(scan.has_time() ? DeskewScan(scan, s.LastStepVelocity()) : scan, s.T_body_lidar, s.options));
  Cloud first_points;
  Cloud::Ptr scan_body = VoxelCentroids(*cropped, s.options.voxel_m, &first_points);
  LidarFrameResult result;
  result.scan_points = static_cast<int>(scan_body->size());
  if (result.scan_points < kMinScanPoints)
    throw InputError("the scan keeps " + std::to_string(result.scan_points) + " of " +
                     std::to_string(scan.size()) + " points after range cropping and voxel filtering (at least " +
                     std::to_string(kMinScanPoints) + " are needed)");
  if (s.poses.empty()) {
    s.AddPose(Eigen::Isometry3d::Identity(), timestamp);
    s.AddKeyframe(*scan_body, s.poses.back());
    s.KeepReference(cropped, s.poses.back(), true);
    result.keyframe = true;
    result.registered_points = result.scan_points;
    result.map_points = static_cast<int>(s.map->size());
    return result;
  }
  const Eigen::Isometry3d guess = s.ConstantVelocityGuess();
  result.map_points = static_cast<int>(s.map->size());
  result.T_w_b = guess;
  result.converged = s.Register(scan_body, guess, &result.T_w_b);
  if (s.options.reject_moving && result.converged) {
    // Register again with only the returns the reference scan confirms at
    // the first estimate: traffic would otherwise pull the pose along.
    const Cloud::Ptr static_body = StaticVoxels(*scan_body, first_points, s.reference_pose.inverse() * result.T_w_b,
                                                s.reference_tree, s.options);
    if (static_cast<int>(static_body->size()) >= kMinScanPoints) {
      scan_body = static_body;
      result.converged = s.Register(scan_body, result.T_w_b, &result.T_w_b);
    }
  }
  result.registered_points = static_cast<int>(scan_body->size());
  if (result.converged) result.fitness = s.registration->getFitnessScore(s.options.max_correspondence_m);
  s.AddPose(result.T_w_b, timestamp);
  const bool keyframe = s.IsNewKeyframe(result.T_w_b);
  if (keyframe) {
    s.AddKeyframe(*scan_body, result.T_w_b);
    result.keyframe = true;
  }
  s.KeepReference(cropped, result.T_w_b, keyframe);
  return result;
}

LidarFrameResult LidarOdometry::Predict(double timestamp) {
  State& s = *state_;
  LidarFrameResult result;
  result.converged = false;
  if (!s.poses.empty()) {
    result.T_w_b = s.ConstantVelocityGuess();
    result.map_points = static_cast<int>(s.map->size());
    s.AddPose(result.T_w_b, timestamp);
  }
  return result;
}

}  // namespace pdlvo
