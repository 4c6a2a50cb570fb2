#pragma once
// A spinning multi-beam LiDAR (Velodyne HDL-32E / HDL-64E) ray-cast into the
// synthetic scene.
#include <functional>
#include <random>
#include <vector>

#include "geometry/se3.h"
#include "lidar/lidar_scan.h"
#include "synthetic/scene.h"

namespace pdlvo::synthetic {

struct LidarModel {
  std::vector<double> elevations_rad;  // one per beam, ascending, in the sensor frame (x forward, z up)
  int azimuth_steps = 2250;            // firings per revolution
  double rate_hz = 10.0;               // revolutions per second
  double range_noise_m = 0.02;         // Gaussian sigma
  double dropout_probability = 0.02;   // returns lost at random
  double min_range_m = 1.0;
  double max_range_m = 100.0;

  static LidarModel Hdl32e();
  static LidarModel Hdl64e();
};

struct LidarSweepOptions {
  // When true, each firing is cast from the sensor pose at its own time and
  // its point stays in that sensor frame (what a real driver outputs); when
  // false, every ray is cast from the pose at the frame time.
  bool motion_distortion = false;
};

// One revolution centred on frame_time (firing times frame_time - T/2 ..
// frame_time + T/2, T = 1 / rate). T_scene_sensor(t) gives the sensor pose in
// the scene at time t. Points are returned in the output frame,
// p_out = T_out_sensor * p_sensor, with per-point time relative to frame_time
// and intensity from the surface's lidar_reflectivity (with incidence
// falloff). Deterministic given the rng state.
//
// Firing k (k = 0 .. steps - 1) is at time frame_time + (k / steps - 0.5) / rate
// and azimuth 2 pi k / steps clockwise seen from above (like a Velodyne): it
// starts forward (+x) and turns to the right (-y), so a point's direction is
// (cos e cos a, -cos e sin a, sin e). Points are ordered by firing, then beam.
// Intensity is in [0, 1] (like KITTI's reflectance):
// clamp(lidar_reflectivity * |cos(incidence angle)|, 0, 1).
LidarScan SimulateSweep(const Scene& scene, const std::function<Eigen::Isometry3d(double)>& T_scene_sensor,
                        double frame_time, const LidarModel& model, const LidarSweepOptions& options,
                        const Eigen::Isometry3d& T_out_sensor, std::mt19937_64& rng);

}  // namespace pdlvo::synthetic
