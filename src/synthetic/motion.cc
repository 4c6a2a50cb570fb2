#include "synthetic/motion.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/se3.h"

namespace pdlvo::synthetic {
namespace {

// Vibration frequencies (Hz): a few incommensurate ones.
constexpr double kVibrationHz[3] = {1.3, 3.1, 7.7};

struct Command {
  double speed, yaw_rate, duration;
};

Command ToCommand(const MotionSegment& s) {
  switch (s.kind) {
    case MotionSegment::Kind::kStraight:
      CHECK_GT(s.speed_mps, 0.0);
      return {s.speed_mps, 0.0, s.length_m / s.speed_mps};
    case MotionSegment::Kind::kTurn: {
      CHECK_GT(s.speed_mps, 0.0);
      CHECK_GT(s.radius_m, 0.0);
      const double yaw_rate = std::copysign(s.speed_mps / s.radius_m, s.angle_rad);
      return {s.speed_mps, yaw_rate, std::abs(s.angle_rad) / std::abs(yaw_rate)};
    }
    case MotionSegment::Kind::kTurnInPlace:
      CHECK_GT(s.yaw_rate_rad_s, 0.0);
      return {0.0, std::copysign(s.yaw_rate_rad_s, s.angle_rad), std::abs(s.angle_rad) / s.yaw_rate_rad_s};
    case MotionSegment::Kind::kStop:
      return {0.0, 0.0, s.duration_s};
  }
  return {0.0, 0.0, 0.0};
}

}  // namespace

SmoothTrajectory::SmoothTrajectory(const MotionOptions& options, double min_duration_s) : options_(options) {
  CHECK(!options.segments.empty());
  std::vector<Command> commands;
  double total = 0.0;
  while (total < min_duration_s + 1.0) {
    for (const MotionSegment& s : options.segments) {
      commands.push_back(ToCommand(s));
      total += commands.back().duration;
    }
    CHECK_GT(total, 0.0) << "motion segments without duration";
  }
  duration_ = min_duration_s;
  // Three cascaded first-order filters per command channel.
  double fs[3] = {0, 0, 0}, fw[3] = {0, 0, 0};
  const double alpha = dt_ / (options.filter_time_constant_s + dt_);
  State s{0.0, 0.0, 0.0, 0.0, 0.0};
  double distance = 0.0;
  std::size_t command = 0;
  double command_end = commands[0].duration;
  const int steps = static_cast<int>(std::ceil(duration_ / dt_)) + 2;
  states_.reserve(steps);
  distance_.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt_;
    while (command + 1 < commands.size() && t >= command_end) command_end += commands[++command].duration;
    states_.push_back(s);
    distance_.push_back(distance);
    fs[0] += alpha * (commands[command].speed - fs[0]);
    fw[0] += alpha * (commands[command].yaw_rate - fw[0]);
    for (int i = 1; i < 3; ++i) {
      fs[i] += alpha * (fs[i - 1] - fs[i]);
      fw[i] += alpha * (fw[i - 1] - fw[i]);
    }
    s.speed = fs[2];
    s.yaw_rate = fw[2];
    // Midpoint integration of the unicycle.
    const double mid_yaw = s.yaw + 0.5 * dt_ * s.yaw_rate;
    s.x += dt_ * s.speed * std::cos(mid_yaw);
    s.y += dt_ * s.speed * std::sin(mid_yaw);
    s.yaw += dt_ * s.yaw_rate;
    distance += dt_ * s.speed;
  }
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  for (int i = 0; i < 3; ++i) {
    roll_phase_[i] = phase(rng);
    pitch_phase_[i] = phase(rng);
  }
  bob_phase_ = phase(rng);
}

SmoothTrajectory::State SmoothTrajectory::StateAt(double t) const {
  const double f = std::clamp(t, 0.0, duration_) / dt_;
  const std::size_t i = std::min(static_cast<std::size_t>(f), states_.size() - 2);
  const double w = f - static_cast<double>(i);
  const State& a = states_[i];
  const State& b = states_[i + 1];
  return {a.x + w * (b.x - a.x), a.y + w * (b.y - a.y), a.yaw + w * (b.yaw - a.yaw),
          a.speed + w * (b.speed - a.speed), a.yaw_rate + w * (b.yaw_rate - a.yaw_rate)};
}

Eigen::Isometry3d SmoothTrajectory::T_scene_body(double t) const {
  const State s = StateAt(t);
  double roll = 0.0, pitch = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double w = 2.0 * M_PI * kVibrationHz[i] * t;
    roll += options_.vibration_rad / (i + 1) * std::sin(w + roll_phase_[i]);
    pitch += options_.vibration_rad / (i + 1) * std::sin(1.1 * w + pitch_phase_[i]);
  }
  const double z = options_.body_height_m + options_.bob_m * std::sin(2.0 * M_PI * 2.3 * t + bob_phase_);
  const Eigen::Matrix3d R_scene_vehicle = (Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                              .toRotationMatrix();
  Eigen::Matrix3d R_vehicle_body = Eigen::Matrix3d::Identity();
  if (options_.body == BodyConvention::kFrd) R_vehicle_body = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return MakeIsometry(Eigen::Matrix3d(R_scene_vehicle * R_vehicle_body), Eigen::Vector3d(s.x, s.y, z));
}

std::vector<PathSample> SmoothTrajectory::Path(double spacing_m) const {
  std::vector<PathSample> path;
  double next = 0.0;
  double last_yaw = states_[0].yaw;
  for (std::size_t k = 0; k < states_.size(); ++k) {
    const bool turned = std::abs(states_[k].yaw - last_yaw) > 0.2;
    if (distance_[k] >= next || turned || k == 0) {
      path.push_back(PathSample{k * dt_, distance_[k], Eigen::Vector2d(states_[k].x, states_[k].y), states_[k].yaw});
      next = distance_[k] + spacing_m;
      last_yaw = states_[k].yaw;
    }
  }
  return path;
}

}  // namespace pdlvo::synthetic
