#pragma once
// Smooth body trajectories for the synthetic world.
//
// A motion is a list of segments (drive straight, turn on a radius, turn in
// place, stop). Commanded forward speed and yaw rate pass through three
// cascaded first-order filters, so speed and yaw rate are twice continuously
// differentiable and acceleration (linear and angular) is continuous. The
// planar state is integrated at 1 kHz and interpolated in between; small
// roll/pitch vibration and a vertical bob are added as sums of sinusoids.
// The scene frame has z up; the vehicle frame is x forward, y left, z up at
// the body height; the body frame is the vehicle frame (flu) or
// x forward, y right, z down (frd, as NCLT's).
#include <Eigen/Geometry>

#include <vector>

namespace pdlvo::synthetic {

struct MotionSegment {
  enum class Kind { kStraight, kTurn, kTurnInPlace, kStop };
  Kind kind = Kind::kStraight;
  double length_m = 0.0;      // straight
  double angle_rad = 0.0;     // turns: signed, positive = left
  double radius_m = 0.0;      // turn on a radius
  double yaw_rate_rad_s = 0.0;  // turn in place
  double duration_s = 0.0;    // stop
  double speed_mps = 1.5;     // straight and turn
};

enum class BodyConvention { kFlu, kFrd };

struct MotionOptions {
  std::vector<MotionSegment> segments;
  double filter_time_constant_s = 0.25;  // of each of the three filters
  double body_height_m = 1.0;
  BodyConvention body = BodyConvention::kFrd;
  double vibration_rad = 0.003;  // roll/pitch amplitude
  double bob_m = 0.005;          // vertical amplitude
  unsigned seed = 1;             // phases of the vibration
};

// A planar sample of the path, for laying the world out around it.
struct PathSample {
  double time = 0.0;
  double distance = 0.0;  // travelled, metres
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;   // yaw of the vehicle x axis
};

class SmoothTrajectory {
 public:
  // The motion lasts at least min_duration_s: the segment list repeats if it is shorter.
  SmoothTrajectory(const MotionOptions& options, double min_duration_s);

  double duration() const { return duration_; }
  Eigen::Isometry3d T_scene_body(double t) const;
  // Samples every `spacing_m` metres of travel (and at every turn in place).
  std::vector<PathSample> Path(double spacing_m) const;

 private:
  struct State {
    double x, y, yaw, speed, yaw_rate;
  };
  State StateAt(double t) const;

  MotionOptions options_;
  double dt_ = 1e-3;
  double duration_ = 0.0;
  std::vector<State> states_;
  std::vector<double> distance_;
  double roll_phase_[3], pitch_phase_[3], bob_phase_;
};

}  // namespace pdlvo::synthetic
