#include "synthetic/lidar_simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdlvo::synthetic {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A closed box room: walls x = kLo.x / kHi.x, y = kLo.y / kHi.y (thick boxes),
// floor z = 0 and ceiling z = kHi.z (planes). Each face class has its own
// material so that intensities can be checked per surface.
const Eigen::Vector3d kLo(-10.0, -7.0, 0.0);
const Eigen::Vector3d kHi(12.0, 9.0, 4.0);

struct Reflectivities {
  float wall = 0.8f, floor = 0.4f, ceiling = 0.6f;
};

Scene MakeRoom(const Reflectivities& r = {}) {
  Scene scene;
  Material wall;
  wall.lidar_reflectivity = r.wall;
  Material floor;
  floor.lidar_reflectivity = r.floor;
  Material ceiling;
  ceiling.lidar_reflectivity = r.ceiling;
  const int wall_id = scene.AddMaterial(wall);
  const int floor_id = scene.AddMaterial(floor);
  const int ceiling_id = scene.AddMaterial(ceiling);
  const Eigen::Vector3d mid = 0.5 * (kLo + kHi);
  const Eigen::Vector3d half = 0.5 * (kHi - kLo);
  // Walls 1 m thick, overlapping at the corners and reaching past floor and ceiling.
  for (double side : {-1.0, 1.0}) {
    scene.AddBox({Eigen::Vector3d(mid.x() + side * (half.x() + 0.5), mid.y(), mid.z()),
                  Eigen::Vector3d(0.5, half.y() + 1.0, half.z() + 1.0), 0.0},
                 wall_id);
    scene.AddBox({Eigen::Vector3d(mid.x(), mid.y() + side * (half.y() + 0.5), mid.z()),
                  Eigen::Vector3d(half.x() + 1.0, 0.5, half.z() + 1.0), 0.0},
                 wall_id);
  }
  scene.AddPlane(kLo.z(), false, [floor_id](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
    *uv = xy;
    return floor_id;
  });
  scene.AddPlane(kHi.z(), true, [ceiling_id](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
    *uv = xy;
    return ceiling_id;
  });
  scene.Build();
  return scene;
}

// Exit of a ray from inside the room: distance and the axis of the face hit
// (0, 1: walls, 2: floor or ceiling).
struct RoomExit {
  double distance = std::numeric_limits<double>::infinity();
  int axis = -1;
};

RoomExit ExitRoom(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  RoomExit exit;
  for (int a = 0; a < 3; ++a) {
    if (direction[a] == 0.0) continue;
    const double t = ((direction[a] > 0.0 ? kHi[a] : kLo[a]) - origin[a]) / direction[a];
    if (t < exit.distance) exit = {t, a};
  }
  return exit;
}

// Distance from a scene point to the nearest of the six room faces.
double DistanceToNearestFace(const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) d = std::min({d, std::abs(p[a] - kLo[a]), std::abs(p[a] - kHi[a])});
  return d;
}

// The face a scene point lies on (2 * axis + (0: low, 1: high)), or -1.
int FaceOf(const Eigen::Vector3d& p, double tolerance) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(p[a] - kLo[a]) < tolerance) return 2 * a;
    if (std::abs(p[a] - kHi[a]) < tolerance) return 2 * a + 1;
  }
  return -1;
}

Eigen::Vector3d Point(const LidarScan& scan, std::size_t i) {
  const pcl::PointXYZI& p = scan.points[i];
  return Eigen::Vector3d(p.x, p.y, p.z);
}

// Expected unit ray of firing k, beam b in the sensor frame (clockwise spin).
Eigen::Vector3d BeamDirection(const LidarModel& model, int k, int b) {
  const double azimuth = 2.0 * M_PI * k / model.azimuth_steps;
  const double e = model.elevations_rad[b];
  return Eigen::Vector3d(std::cos(e) * std::cos(azimuth), -std::cos(e) * std::sin(azimuth), std::sin(e));
}

LidarModel Exact(LidarModel model) {
  model.range_noise_m = 0.0;
  model.dropout_probability = 0.0;
  return model;
}

// A static sensor pose near the room centre, slightly rolled and yawed.
Eigen::Isometry3d SensorPose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(0.4, 0.7, 1.7));
  T.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
  return T;
}

LidarScan StaticSweep(const Scene& scene, const LidarModel& model, uint64_t seed,
                      const Eigen::Isometry3d& T_out_sensor = Eigen::Isometry3d::Identity()) {
  std::mt19937_64 rng(seed);
  return SimulateSweep(
      scene, [](double) { return SensorPose(); }, 10.0, model, LidarSweepOptions{}, T_out_sensor, rng);
}

TEST(LidarModel, Hdl32eBeamsAreThePublishedTable) {
  const LidarModel model = LidarModel::Hdl32e();
  // Velodyne HDL-32E manual, vertical angles in degrees.
  const double published[32] = {-30.67, -29.33, -28.00, -26.67, -25.33, -24.00, -22.67, -21.33,
                                -20.00, -18.67, -17.33, -16.00, -14.67, -13.33, -12.00, -10.67,
                                -9.33,  -8.00,  -6.67,  -5.33,  -4.00,  -2.67,  -1.33,  0.00,
                                1.33,   2.67,   4.00,   5.33,   6.67,   8.00,   9.33,   10.67};
  ASSERT_EQ(model.elevations_rad.size(), 32u);
  for (int k = 0; k < 32; ++k) {
    EXPECT_NEAR(model.elevations_rad[k] / kDeg, published[k], 0.005) << k;
    EXPECT_NEAR(model.elevations_rad[k], (-92.0 / 3.0 + 4.0 / 3.0 * k) * kDeg, 1e-12) << k;
  }
  EXPECT_EQ(model.azimuth_steps, 2250);
  EXPECT_EQ(model.rate_hz, 10.0);
  EXPECT_EQ(model.range_noise_m, 0.02);
  EXPECT_EQ(model.dropout_probability, 0.02);
  EXPECT_EQ(model.min_range_m, 1.0);
  EXPECT_EQ(model.max_range_m, 100.0);
}

TEST(LidarModel, Hdl64eHasTwoBlocks) {
  const LidarModel model = LidarModel::Hdl64e();
  ASSERT_EQ(model.elevations_rad.size(), 64u);
  EXPECT_NEAR(model.elevations_rad.front() / kDeg, -24.33, 1e-9);
  EXPECT_NEAR(model.elevations_rad[31] / kDeg, -8.83, 1e-9);
  EXPECT_NEAR(model.elevations_rad[32] / kDeg, -8.33, 1e-9);
  EXPECT_NEAR(model.elevations_rad.back() / kDeg, 2.0, 1e-9);
  for (int k = 1; k < 32; ++k) {
    EXPECT_NEAR((model.elevations_rad[k] - model.elevations_rad[k - 1]) / kDeg, 0.5, 1e-9) << k;
    EXPECT_NEAR((model.elevations_rad[32 + k] - model.elevations_rad[31 + k]) / kDeg, 10.33 / 31.0, 1e-9) << k;
  }
  EXPECT_EQ(model.azimuth_steps, 4000);
  EXPECT_EQ(model.rate_hz, 10.0);
  EXPECT_EQ(model.max_range_m, 120.0);
}

TEST(SimulateSweep, ExactSweepInAClosedRoomHitsTheWalls) {
  const Scene scene = MakeRoom();
  const LidarModel model = Exact(LidarModel::Hdl32e());
  const LidarScan scan = StaticSweep(scene, model, 1);
  const int beams = static_cast<int>(model.elevations_rad.size());
  ASSERT_EQ(scan.size(), static_cast<std::size_t>(beams * model.azimuth_steps));
  ASSERT_EQ(scan.time.size(), scan.size());
  const Eigen::Isometry3d T = SensorPose();
  double worst_direction = 0.0, worst_range = 0.0, worst_face = 0.0, worst_elevation = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const int k = static_cast<int>(i) / beams, b = static_cast<int>(i) % beams;
    const Eigen::Vector3d p = Point(scan, i);
    const Eigen::Vector3d u = BeamDirection(model, k, b);
    worst_direction = std::max(worst_direction, (p.normalized() - u).norm());
    worst_range = std::max(worst_range, std::abs(p.norm() - ExitRoom(T.translation(), T.linear() * u).distance));
    worst_face = std::max(worst_face, DistanceToNearestFace(T * p));
    const double elevation = std::atan2(p.z(), p.head<2>().norm());
    worst_elevation = std::max(worst_elevation, std::abs(elevation - model.elevations_rad[b]));
  }
  // Float coordinates of points up to ~16 m away: ~1e-6 m.
  EXPECT_LT(worst_direction, 1e-6);
  EXPECT_LT(worst_range, 1e-5);
  EXPECT_LT(worst_face, 1e-5);
  EXPECT_LT(worst_elevation, 1e-6);
}

TEST(SimulateSweep, Hdl64eSweepIsComplete) {
  const Scene scene = MakeRoom();
  const LidarModel model = Exact(LidarModel::Hdl64e());
  const LidarScan scan = StaticSweep(scene, model, 1);
  ASSERT_EQ(scan.size(), 64u * 4000u);
  const Eigen::Isometry3d T = SensorPose();
  double worst_face = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    worst_face = std::max(worst_face, DistanceToNearestFace(T * Point(scan, i)));
  }
  EXPECT_LT(worst_face, 1e-5);
}

TEST(SimulateSweep, RangeNoiseHasTheModelSigma) {
  const Scene scene = MakeRoom();
  LidarModel model = LidarModel::Hdl32e();
  model.dropout_probability = 0.0;
  const LidarScan scan = StaticSweep(scene, model, 2);
  ASSERT_EQ(scan.size(), 32u * 2250u);
  const Eigen::Isometry3d T = SensorPose();
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p = Point(scan, i);
    // Residual along the ray against the wall it hits.
    const double residual = p.norm() - ExitRoom(T.translation(), T.linear() * p.normalized()).distance;
    sum += residual;
    sum2 += residual * residual;
  }
  const double n = static_cast<double>(scan.size());
  const double mean = sum / n;
  const double sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, 0.02, 0.002);
  EXPECT_NEAR(mean, 0.0, 5.0 * 0.02 / std::sqrt(n));
}

TEST(SimulateSweep, DropoutRemovesTheModelFraction) {
  const Scene scene = MakeRoom();
  const double rays = 32.0 * 2250.0;
  for (double p : {0.02, 0.25}) {
    LidarModel model = Exact(LidarModel::Hdl32e());
    model.dropout_probability = p;
    const LidarScan scan = StaticSweep(scene, model, 3);
    const double sigma = std::sqrt(rays * p * (1.0 - p));
    EXPECT_NEAR(static_cast<double>(scan.size()), rays * (1.0 - p), 5.0 * sigma) << p;
  }
}

TEST(SimulateSweep, DropoutPatternDoesNotDependOnTheNoiseLevel) {
  const Scene scene = MakeRoom();
  LidarModel exact = Exact(LidarModel::Hdl32e());
  exact.dropout_probability = 0.1;
  LidarModel noisy = exact;
  noisy.range_noise_m = 0.02;
  const LidarScan a = StaticSweep(scene, exact, 4);
  const LidarScan b = StaticSweep(scene, noisy, 4);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, (Point(a, i).normalized() - Point(b, i).normalized()).norm());
    ASSERT_EQ(a.time[i], b.time[i]) << i;
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(SimulateSweep, TimesSpanOneRevolutionAndFollowTheAzimuth) {
  const Scene scene = MakeRoom();
  for (double rate : {10.0, 5.0}) {
    LidarModel model = Exact(LidarModel::Hdl32e());
    model.rate_hz = rate;
    const LidarScan scan = StaticSweep(scene, model, 5);
    ASSERT_EQ(scan.size(), 32u * 2250u);
    ASSERT_EQ(scan.time.size(), scan.size());
    const double period = 1.0 / rate;
    EXPECT_FLOAT_EQ(scan.time.front(), static_cast<float>(-0.5 * period));
    EXPECT_LT(scan.time.back(), 0.5 * period);
    EXPECT_NEAR(scan.time.back(), 0.5 * period - period / model.azimuth_steps, 1e-7);
    double worst_index_time = 0.0, worst_azimuth_time = 0.0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const int k = static_cast<int>(i) / 32;
      worst_index_time = std::max(
          worst_index_time, std::abs(scan.time[i] - (static_cast<double>(k) / model.azimuth_steps - 0.5) * period));
      if (i > 0) {
        ASSERT_GE(scan.time[i], scan.time[i - 1]) << i;
      }
      // Clockwise azimuth of the point, in [0, 2 pi), gives its time.
      const Eigen::Vector3d p = Point(scan, i);
      double azimuth = std::atan2(-p.y(), p.x());
      if (azimuth < -1e-6) azimuth += 2.0 * M_PI;
      worst_azimuth_time =
          std::max(worst_azimuth_time, std::abs(scan.time[i] - (azimuth / (2.0 * M_PI) - 0.5) * period));
    }
    EXPECT_LT(worst_index_time, 1e-7) << rate;
    EXPECT_LT(worst_azimuth_time, 1e-6) << rate;
  }
}

// Sensor at `origin` moving at `velocity` (scene frame) and yawing at `yaw_rate`.
struct Motion {
  Eigen::Vector3d origin = Eigen::Vector3d(0.4, 0.7, 1.7);
  Eigen::Vector3d velocity = Eigen::Vector3d(10.0, 0.0, 0.0);
  double yaw_rate = 0.0;
  double frame_time = 50.0;

  Eigen::Isometry3d operator()(double t) const {
    const double dt = t - frame_time;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(origin + dt * velocity);
    T.rotate(Eigen::AngleAxisd(0.2 + yaw_rate * dt, Eigen::Vector3d::UnitZ()));
    return T;
  }
};

LidarScan MovingSweep(const Scene& scene, const Motion& motion, bool distortion, uint64_t seed) {
  std::mt19937_64 rng(seed);
  LidarSweepOptions options;
  options.motion_distortion = distortion;
  return SimulateSweep(scene, motion, motion.frame_time, Exact(LidarModel::Hdl32e()), options,
                       Eigen::Isometry3d::Identity(), rng);
}

TEST(SimulateSweep, MotionDistortionShiftsPointsByVelocityTimesTime) {
  const Scene scene = MakeRoom();
  Motion motion;  // 10 m/s along the scene x, constant yaw
  const LidarScan still = MovingSweep(scene, motion, false, 6);
  const LidarScan moving = MovingSweep(scene, motion, true, 6);
  ASSERT_EQ(still.size(), moving.size());
  const Eigen::Isometry3d T_frame = motion(motion.frame_time);
  int across = 0, along = 0;
  double worst_across = 0.0, worst_along = 0.0, worst_undistorted = 0.0, largest_raw_error = 0.0;
  for (std::size_t i = 0; i < moving.size(); ++i) {
    const double t = moving.time[i];
    const Eigen::Vector3d p_still = Point(still, i), p_moving = Point(moving, i);
    const Eigen::Isometry3d T_t = motion(motion.frame_time + t);
    // Un-distorted with the known motion: back on the walls.
    const Eigen::Vector3d corrected = T_frame.inverse() * T_t * p_moving;
    worst_undistorted = std::max(worst_undistorted, DistanceToNearestFace(T_frame * corrected));
    largest_raw_error = std::max(largest_raw_error, DistanceToNearestFace(T_frame * p_moving));
    // The same ray from an origin moved by v t: on the walls across the motion
    // the point moves along the ray by v t in x; on faces parallel to the
    // motion it does not move at all.
    const int face_still = FaceOf(T_frame * p_still, 1e-4), face_moving = FaceOf(T_t * p_moving, 1e-4);
    if (face_still != face_moving) continue;  // near a corner: different faces
    const Eigen::Vector3d shift = T_frame.linear() * (p_still - p_moving);
    if (face_still / 2 == 0) {
      ++across;
      worst_across = std::max(worst_across, std::abs(shift.x() - motion.velocity.x() * t));
    } else {
      ++along;
      worst_along = std::max(worst_along, shift.norm());
    }
  }
  EXPECT_GT(across, 5000);
  EXPECT_GT(along, 5000);
  EXPECT_LT(worst_across, 1e-4);
  EXPECT_LT(worst_along, 1e-4);
  EXPECT_LT(worst_undistorted, 1e-4);
  EXPECT_GT(largest_raw_error, 0.4);  // ~ v T / 2 = 0.5 m at the ends of the sweep
}

TEST(SimulateSweep, UndistortingWithTheKnownMotionRecoversTheWalls) {
  const Scene scene = MakeRoom();
  Motion motion;
  motion.velocity = Eigen::Vector3d(6.0, -8.0, 0.5);
  motion.yaw_rate = 1.0;
  const LidarScan scan = MovingSweep(scene, motion, true, 7);
  ASSERT_EQ(scan.size(), 32u * 2250u);
  const Eigen::Isometry3d T_frame = motion(motion.frame_time);
  double worst = 0.0, largest_raw_error = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p = Point(scan, i);
    const Eigen::Vector3d corrected = T_frame.inverse() * motion(motion.frame_time + scan.time[i]) * p;
    worst = std::max(worst, DistanceToNearestFace(T_frame * corrected));
    largest_raw_error = std::max(largest_raw_error, DistanceToNearestFace(T_frame * p));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(largest_raw_error, 0.4);
}

TEST(SimulateSweep, OutputFrameIsApplied) {
  const Scene scene = MakeRoom();
  const LidarModel model = LidarModel::Hdl32e();  // with noise and dropout
  Eigen::Isometry3d T_out_sensor = Eigen::Isometry3d::Identity();
  T_out_sensor.translate(Eigen::Vector3d(0.3, -1.2, 0.8));
  T_out_sensor.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()));
  const LidarScan sensor = StaticSweep(scene, model, 8);
  const LidarScan out = StaticSweep(scene, model, 8, T_out_sensor);
  ASSERT_EQ(sensor.size(), out.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    worst = std::max(worst, (Point(out, i) - T_out_sensor * Point(sensor, i)).norm());
    ASSERT_EQ(out.time[i], sensor.time[i]);
    ASSERT_EQ(out.points[i].intensity, sensor.points[i].intensity);
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(SimulateSweep, IntensityIsReflectivityTimesCosineOfIncidence) {
  const Reflectivities r;
  const Scene scene = MakeRoom(r);
  const LidarModel model = Exact(LidarModel::Hdl32e());
  const LidarScan scan = StaticSweep(scene, model, 9);
  const Eigen::Isometry3d T = SensorPose();
  double worst = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float intensity = scan.points[i].intensity;
    ASSERT_GE(intensity, 0.0f);
    ASSERT_LE(intensity, 1.0f);
    const Eigen::Vector3d u = T.linear() * Point(scan, i).normalized();
    const RoomExit exit = ExitRoom(T.translation(), u);
    const double cos_incidence = std::abs(u[exit.axis]);
    const double reflectivity = exit.axis < 2 ? r.wall : (u.z() < 0.0 ? r.floor : r.ceiling);
    worst = std::max(worst, std::abs(intensity - reflectivity * cos_incidence));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(SimulateSweep, IntensityIsLargerAtNormalThanAtGrazingIncidence) {
  // One long wall y = 2 to the left of the sensor; the horizontal beam sweeps
  // it from grazing (far ahead / behind) to normal (straight left).
  Scene scene;
  Material wall;
  wall.lidar_reflectivity = 0.8f;
  scene.AddBox({Eigen::Vector3d(0.0, 2.5, 0.0), Eigen::Vector3d(100.0, 0.5, 10.0), 0.0}, scene.AddMaterial(wall));
  scene.Build();
  const LidarModel model = Exact(LidarModel::Hdl32e());
  const int horizontal = 23;
  ASSERT_EQ(model.elevations_rad[horizontal], 0.0);
  std::mt19937_64 rng(13);
  const LidarScan scan = SimulateSweep(
      scene, [](double) { return Eigen::Isometry3d::Identity(); }, 0.0, model, LidarSweepOptions{},
      Eigen::Isometry3d::Identity(), rng);
  float normal = 0.0f, grazing = 1.0f;
  int num_grazing = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p = Point(scan, i);
    if (std::abs(p.z()) > 1e-6) continue;  // the horizontal beam only
    const double cos_incidence = std::abs(p.normalized().y());
    if (cos_incidence > 0.999) normal = std::max(normal, scan.points[i].intensity);
    if (cos_incidence < 0.1) {
      grazing = std::min(grazing, scan.points[i].intensity);
      ++num_grazing;
    }
  }
  EXPECT_GT(num_grazing, 10);
  EXPECT_GT(normal, 0.79f);
  EXPECT_LT(grazing, 0.08f);
}

TEST(SimulateSweep, IntensityIsClampedToOne) {
  Reflectivities r;
  r.wall = 3.0f;
  const Scene scene = MakeRoom(r);
  const LidarScan scan = StaticSweep(scene, Exact(LidarModel::Hdl32e()), 10);
  float largest = 0.0f;
  for (const pcl::PointXYZI& p : scan.points) largest = std::max(largest, p.intensity);
  EXPECT_EQ(largest, 1.0f);
}

TEST(SimulateSweep, KeepsOnlyReturnsWithinTheRangeLimits) {
  // Ground only, sensor 2 m above it: beam b meets the ground at 2 / sin(-e_b).
  Scene scene;
  Material ground;
  const int ground_id = scene.AddMaterial(ground);
  scene.AddPlane(0.0, false, [ground_id](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
    *uv = xy;
    return ground_id;
  });
  // A box 0.5 m in front: closer than the minimum range, it hides what is behind.
  scene.AddBox({Eigen::Vector3d(0.7, 0.0, 2.0), Eigen::Vector3d(0.2, 0.3, 0.3), 0.0}, ground_id);
  scene.Build();
  LidarModel model = Exact(LidarModel::Hdl32e());
  model.min_range_m = 3.0;
  model.max_range_m = 40.0;
  std::mt19937_64 rng(11);
  const Eigen::Isometry3d pose(Eigen::Translation3d(0.0, 0.0, 2.0));
  const LidarScan scan = SimulateSweep(
      scene, [&](double) { return pose; }, 0.0, model, LidarSweepOptions{}, Eigen::Isometry3d::Identity(), rng);
  std::size_t expected = 0;
  for (double e : model.elevations_rad) {
    if (e < 0.0 && 2.0 / std::sin(-e) >= 3.0 && 2.0 / std::sin(-e) <= 40.0) expected += model.azimuth_steps;
  }
  // Rays into the box (|azimuth| < 26 deg, |elevation| < 26 deg) return nothing.
  std::size_t hidden = 0;
  for (int k = 0; k < model.azimuth_steps; ++k) {
    for (int b = 0; b < 32; ++b) {
      const Eigen::Vector3d u = BeamDirection(model, k, b);
      const double e = model.elevations_rad[b];
      if (e < 0.0 && 2.0 / std::sin(-e) >= 3.0 && 2.0 / std::sin(-e) <= 40.0 && u.x() > 0.0 &&
          std::abs(0.5 * u.y() / u.x()) <= 0.3 && std::abs(0.5 * u.z() / u.x()) <= 0.3) {
        ++hidden;
      }
    }
  }
  EXPECT_GT(hidden, 100u);
  EXPECT_EQ(scan.size(), expected - hidden);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d p = Point(scan, i);
    ASSERT_GE(p.norm(), 3.0 - 1e-5);
    ASSERT_LE(p.norm(), 40.0 + 1e-5);
    ASSERT_NEAR(p.z(), -2.0, 1e-5);
  }
}

TEST(SimulateSweep, IsDeterministicGivenTheSeed) {
  const Scene scene = MakeRoom();
  const LidarModel model = LidarModel::Hdl32e();
  const LidarScan a = StaticSweep(scene, model, 12);
  const LidarScan b = StaticSweep(scene, model, 12);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i].x, b.points[i].x) << i;
    ASSERT_EQ(a.points[i].y, b.points[i].y) << i;
    ASSERT_EQ(a.points[i].z, b.points[i].z) << i;
    ASSERT_EQ(a.points[i].intensity, b.points[i].intensity) << i;
    ASSERT_EQ(a.time[i], b.time[i]) << i;
  }
  // Another seed: other noise on (nearly) every ray.
  LidarModel no_dropout = model;
  no_dropout.dropout_probability = 0.0;
  const LidarScan c = StaticSweep(scene, no_dropout, 12);
  const LidarScan d = StaticSweep(scene, no_dropout, 13);
  ASSERT_EQ(c.size(), d.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < c.size(); ++i) differ += Point(c, i) != Point(d, i);
  EXPECT_GT(differ, c.size() * 99 / 100);
}

}  // namespace
}  // namespace pdlvo::synthetic
