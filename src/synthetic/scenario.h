#pragma once
// A complete description of a synthetic sequence (data/scenarios/*.yaml):
// world, rig, LiDAR, motion, light, sensor and scheduled effects.
#include <string>
#include <vector>

#include "camera/rig.h"
#include "synthetic/camera_simulator.h"
#include "synthetic/lidar_simulator.h"
#include "synthetic/motion.h"
#include "synthetic/world.h"

namespace pdlvo::synthetic {

struct CameraEffect {
  enum class Kind { kOverexpose, kUnderexpose, kBlackout };
  Kind kind = Kind::kOverexpose;
  int camera = 0;              // rig index
  int first_frame = 0, last_frame = 0;  // inclusive
  double factor = 8.0;         // exposure multiplier (ignored by blackout)
};

struct Scenario {
  std::string name;
  unsigned seed = 1;
  int frames = 300;
  double rate_hz = 5.0;
  std::string rig_file;  // resolved path
  Rig rig;
  MotionOptions motion;
  WorldOptions world;
  LidarModel lidar;
  LidarSweepOptions lidar_sweep;
  Eigen::Isometry3d T_body_lidar_sensor = Eigen::Isometry3d::Identity();  // physical sensor in the body
  RenderOptions render;
  SensorOptions sensor;
  double exposure_time_s = 0.01;
  int blur_samples = 1;  // odd: the middle one is at the frame time
  std::vector<CameraEffect> effects;

  // The exposure multiplier of camera c in frame f (1 without effects).
  double ExposureFactor(int camera, int frame) const;
};

// Reads a scenario; paths inside (the rig) are relative to the scenario's
// folder. Raises InputError naming the file and key on any fault, including
// unknown keys.
Scenario ReadScenarioYaml(const std::string& path);

// The same from the text of a scenario held in memory: `path` only names it in
// error messages, the rig path is relative to `folder`.
Scenario ParseScenarioYaml(const std::string& text, const std::string& path, const std::string& folder);

}  // namespace pdlvo::synthetic
