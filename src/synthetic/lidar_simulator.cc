#include "synthetic/lidar_simulator.h"

#include <algorithm>
#include <cmath>

namespace pdlvo::synthetic {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

LidarModel LidarModel::Hdl32e() {
  LidarModel model;
  // Published HDL-32E beams: -30.67 .. +10.67 deg in 4/3 deg steps, beam 23
  // horizontal (the 1.33 deg of the data sheet is 4/3 rounded).
  model.elevations_rad.resize(32);
  for (int k = 0; k < 32; ++k) model.elevations_rad[k] = (k - 23) * (4.0 / 3.0) * kDegToRad;
  model.azimuth_steps = 2250;  // 0.16 deg at 10 Hz
  model.rate_hz = 10.0;
  model.range_noise_m = 0.02;
  model.dropout_probability = 0.02;
  model.min_range_m = 1.0;
  model.max_range_m = 100.0;
  return model;
}

LidarModel LidarModel::Hdl64e() {
  LidarModel model;
  // HDL-64E (S3 manual): lower block 32 beams -24.33 .. -8.83 deg (1/2 deg
  // apart), upper block 32 beams -8.33 .. +2.0 deg (~1/3 deg apart).
  model.elevations_rad.resize(64);
  for (int k = 0; k < 32; ++k) {
    model.elevations_rad[k] = (-24.33 + 0.5 * k) * kDegToRad;
    model.elevations_rad[32 + k] = (-8.33 + (2.0 + 8.33) * k / 31.0) * kDegToRad;
  }
  model.azimuth_steps = 4000;  // 0.09 deg
  model.rate_hz = 10.0;
  model.range_noise_m = 0.02;
  model.dropout_probability = 0.02;
  model.min_range_m = 1.0;
  model.max_range_m = 120.0;
  return model;
}

LidarScan SimulateSweep(const Scene& scene, const std::function<Eigen::Isometry3d(double)>& T_scene_sensor,
                        double frame_time, const LidarModel& model, const LidarSweepOptions& options,
                        const Eigen::Isometry3d& T_out_sensor, std::mt19937_64& rng) {
  const int num_beams = static_cast<int>(model.elevations_rad.size());
  const int steps = model.azimuth_steps;
  std::vector<double> cos_elevation(num_beams), sin_elevation(num_beams);
  for (int b = 0; b < num_beams; ++b) {
    cos_elevation[b] = std::cos(model.elevations_rad[b]);
    sin_elevation[b] = std::sin(model.elevations_rad[b]);
  }

  // Standard normal scaled by sigma, so that the sequence of random numbers
  // drawn does not depend on the noise level (a zero sigma is allowed).
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  LidarScan scan;
  scan.points.reserve(static_cast<std::size_t>(num_beams) * steps);
  scan.time.reserve(static_cast<std::size_t>(num_beams) * steps);

  Eigen::Isometry3d T_scene_sensor_k = T_scene_sensor(frame_time);
  SurfaceHit hit;
  for (int k = 0; k < steps; ++k) {
    const double dt = (static_cast<double>(k) / steps - 0.5) / model.rate_hz;
    if (options.motion_distortion) T_scene_sensor_k = T_scene_sensor(frame_time + dt);
    // Clockwise seen from above, like a Velodyne: forward (x) at k = 0, then
    // right (-y).
    const double azimuth = 2.0 * M_PI * k / steps;
    const double cos_azimuth = std::cos(azimuth), sin_azimuth = -std::sin(azimuth);
    const Eigen::Matrix3d& R = T_scene_sensor_k.linear();
    Ray ray;
    ray.origin = T_scene_sensor_k.translation();
    for (int b = 0; b < num_beams; ++b) {
      const Eigen::Vector3d direction_sensor(cos_elevation[b] * cos_azimuth, cos_elevation[b] * sin_azimuth,
                                             sin_elevation[b]);
      const double noise = model.range_noise_m * standard_normal(rng);
      const bool dropped = uniform(rng) < model.dropout_probability;
      ray.direction = R * direction_sensor;
      if (dropped || !scene.Intersect(ray, model.max_range_m, &hit) || hit.distance < model.min_range_m) continue;

      const Eigen::Vector3d p_out = T_out_sensor * ((hit.distance + noise) * direction_sensor);
      const double cos_incidence = std::abs(hit.normal.dot(ray.direction));
      const double reflectivity = scene.material(hit.material).lidar_reflectivity;
      pcl::PointXYZI point;
      point.x = static_cast<float>(p_out.x());
      point.y = static_cast<float>(p_out.y());
      point.z = static_cast<float>(p_out.z());
      point.intensity = static_cast<float>(std::clamp(reflectivity * cos_incidence, 0.0, 1.0));
      scan.points.push_back(point);
      scan.time.push_back(static_cast<float>(dt));
    }
  }
  scan.points.width = static_cast<std::uint32_t>(scan.points.size());
  scan.points.height = 1;
  scan.points.is_dense = true;
  return scan;
}

}  // namespace pdlvo::synthetic
