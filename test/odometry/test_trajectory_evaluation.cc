#include "odometry/trajectory_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pdlvo {
namespace {

// A drive at 1.4 m/s round a circle of 10 m radius, one pose every 0.2 s.
Trajectory Circle(int poses, double speed_scale = 1.0) {
  Trajectory trajectory;
  for (int i = 0; i < poses; ++i) {
    const double t = 0.2 * i, angle = 1.4 * t / 10.0;
    StampedPose pose;
    pose.t = t;
    pose.T_w_b.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    pose.T_w_b.translation() = speed_scale * 10.0 * Eigen::Vector3d(std::sin(angle), 1.0 - std::cos(angle), 0.0);
    trajectory.push_back(pose);
  }
  return trajectory;
}

TEST(TrajectoryEvaluation, AteUndoesARigidOffset) {
  const Trajectory truth = Circle(50);
  Trajectory estimate = truth;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  offset.translation() = Eigen::Vector3d(4, -2, 1);
  for (StampedPose& pose : estimate) pose.T_w_b = offset * pose.T_w_b;
  estimate[20].T_w_b.translation().z() += 0.5;
  const auto ate = EvaluateAte(truth, estimate);
  ASSERT_TRUE(ate.has_value());
  ASSERT_EQ(ate->pairs.size(), 50u);
  EXPECT_EQ(ate->poses.est.size(), 50u);
  // One pose 0.5 m off, the rest nearly exact after the alignment.
  EXPECT_GT(ate->ape.errors[20], 0.4);
  EXPECT_LT(ate->ape.errors[0], 0.05);
  EXPECT_NEAR(ate->ape.path_length_m, PathLength(truth), 1e-12);
}

TEST(TrajectoryEvaluation, AteIsUndefinedWithoutAPlaneOfPairs) {
  const Trajectory truth = Circle(50);
  EXPECT_FALSE(EvaluateAte(truth, Trajectory(truth.begin(), truth.begin() + 2)).has_value());
  Trajectory line;
  for (int i = 0; i < 10; ++i) {
    StampedPose pose;
    pose.t = 0.2 * i;
    pose.T_w_b.translation() = Eigen::Vector3d(0.5 * i, 0, 0);
    line.push_back(pose);
  }
  EXPECT_FALSE(EvaluateAte(line, line).has_value());
  Trajectory shifted = truth;
  for (StampedPose& pose : shifted) pose.t += 1.0;  // no stamp within 0.01 s of the truth's first 5
  EXPECT_EQ(EvaluateAte(truth, shifted)->pairs.size(), 45u);
}

TEST(TrajectoryEvaluation, RpeOverOneSecondMeasuresTheScaleError) {
  // A 10% too long estimate is off by 10% of the 1.4 m travelled in 1 s.
  const Trajectory truth = Circle(51), estimate = Circle(51, 1.1);
  const auto rpe = EvaluateRpeOverTime({truth, estimate}, 1.0);
  ASSERT_TRUE(rpe.has_value());
  EXPECT_EQ(rpe->delta_frames, 5);
  EXPECT_EQ(rpe->delta_s, 1.0);
  EXPECT_EQ(rpe->rpe.pairs.size(), 10u);
  EXPECT_NEAR(rpe->rpe.stats.rmse, 0.14, 0.002);
  EXPECT_FALSE(EvaluateRpeOverTime({Circle(5), Circle(5)}, 1.0).has_value());  // 0.8 s of poses
}

}  // namespace
}  // namespace pdlvo
