// The pieces of the capture-time offset search that need no images; the
// search itself is tested through pdlvo_time_offsets (test/tools).
#include "odometry/time_offset_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/errors.h"
#include "geometry/se3.h"

namespace pdlvo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ParabolaMinimum, FindsTheVertexOfASampledParabola) {
  const std::vector<double> x = {-0.03, -0.02, -0.01, 0.0, 0.01, 0.02, 0.03};
  std::vector<double> y;
  for (double v : x) y.push_back(3.0 * (v - 0.0137) * (v - 0.0137) + 2.0);
  ASSERT_TRUE(ParabolaMinimum(x, y).has_value());
  EXPECT_NEAR(*ParabolaMinimum(x, y), 0.0137, 1e-12);
  // Unevenly spaced samples around the vertex.
  const std::vector<double> uneven = {-0.04, -0.01, 0.005, 0.02};
  std::vector<double> z;
  for (double v : uneven) z.push_back((v + 0.004) * (v + 0.004));
  ASSERT_TRUE(ParabolaMinimum(uneven, z).has_value());
  EXPECT_NEAR(*ParabolaMinimum(uneven, z), -0.004, 1e-12);
}

TEST(ParabolaMinimum, NoneWhenTheLowestIsAtAnEndOrANeighbourIsMissing) {
  EXPECT_FALSE(ParabolaMinimum({-1, 0, 1}, {1.0, 2.0, 3.0}).has_value());
  EXPECT_FALSE(ParabolaMinimum({-1, 0, 1}, {3.0, 2.0, 1.0}).has_value());
  EXPECT_FALSE(ParabolaMinimum({-1, 0, 1}, {kNaN, 1.0, 2.0}).has_value());
  // A missing value is no minimum: the lowest finite one is at an end here.
  EXPECT_FALSE(ParabolaMinimum({-1, 0, 1}, {1.0, kNaN, 2.0}).has_value());
  EXPECT_THROW(ParabolaMinimum({-1, 0}, {1.0, 2.0, 3.0}), InputError);
}

TEST(ParabolaMinimum, TiedLowestValuesGiveAVertexBetweenTheFirstTwo) {
  const std::optional<double> flat = ParabolaMinimum({-1, 0, 1, 2}, {5.0, 1.0, 1.0, 1.0});
  ASSERT_TRUE(flat.has_value());
  EXPECT_DOUBLE_EQ(*flat, 0.5);  // the first of the lowest and its neighbour, tied
  const std::optional<double> level = ParabolaMinimum({-2, -1, 0, 1}, {3.0, 1.0, 1.0, 1.0});
  ASSERT_TRUE(level.has_value());
  EXPECT_DOUBLE_EQ(*level, -0.5);
}

TEST(PosesAtFrames, TakesTheNearestPoseWithinTheTolerance) {
  const Trajectory trajectory = {{1.0, MakeIsometry(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 0, 0))},
                                 {1.1004, MakeIsometry(Eigen::Quaterniond::Identity(), Eigen::Vector3d(2, 0, 0))},
                                 {1.3, MakeIsometry(Eigen::Quaterniond::Identity(), Eigen::Vector3d(3, 0, 0))}};
  const std::vector<FrameStamp> stamps = {{0, 0.9995}, {1, 1.1}, {2, 1.2}, {3, 1.3008}};
  const std::vector<std::optional<StampedPose>> poses = PosesAtFrames(trajectory, stamps, 1e-3);
  ASSERT_EQ(poses.size(), 4u);
  ASSERT_TRUE(poses[0] && poses[1] && poses[3]);
  EXPECT_EQ(poses[0]->T_w_b.translation().x(), 1.0);
  EXPECT_EQ(poses[1]->T_w_b.translation().x(), 2.0);
  EXPECT_FALSE(poses[2]);  // 0.1 s from the nearest
  EXPECT_EQ(poses[3]->T_w_b.translation().x(), 3.0);
}

TEST(ReferencePairs, GivesTheRelativeMotionAndTwistsAndSkipsMissingPoses) {
  // The body drives along x at 2 m/s, turning about z at 0.5 rad/s.
  std::vector<std::optional<StampedPose>> reference;
  for (int i = 0; i < 8; ++i) {
    const double t = 0.1 * i;
    reference.push_back(StampedPose{
        t, MakeIsometry(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d::UnitZ())),
                        Eigen::Vector3d(2.0 * t, 0.0, 0.0))});
  }
  reference[5].reset();
  const std::vector<ReferencePair> pairs = ReferencePairs(reference, 0, 7, 1, 2);
  // k + 2 < 8 and neither k, k + 2 nor the poses before them missing:
  // k = 0, 1, 2 (k = 3 and 5 need pose 5, k = 4 needs it for frame 6's twist).
  std::vector<int> keyframes;
  for (const ReferencePair& p : pairs) keyframes.push_back(p.keyframe);
  EXPECT_EQ(keyframes, (std::vector<int>{0, 1, 2}));
  for (const ReferencePair& p : pairs) {
    EXPECT_EQ(p.frame, p.keyframe + 2);
    const Eigen::Isometry3d expected = reference[p.frame]->T_w_b.inverse() * reference[p.keyframe]->T_w_b;
    EXPECT_TRUE(p.T_cur_kf.isApprox(expected, 1e-12));
    EXPECT_TRUE(p.motion.capture_times);
    // Over a step of 0.1 s the body turned by 0.05 rad about z.
    EXPECT_NEAR(p.motion.twist_frame[5], 0.5, 1e-9);
    EXPECT_NEAR(p.motion.twist_keyframe[5], 0.5, 1e-9);
    EXPECT_GT(p.motion.twist_frame[0], 1.9);
  }
  EXPECT_THROW(ReferencePairs(reference, 0, 7, 0, 2), InputError);
}

OffsetCurve Curve(int camera, std::vector<double> rmse) {
  OffsetCurve curve;
  curve.camera = camera;
  curve.shifts_s = {-0.02, -0.01, 0.0, 0.01, 0.02};
  curve.rmse = std::move(rmse);
  curve.best_shift_s = ParabolaMinimum(curve.shifts_s, curve.rmse);
  curve.first_half_rmse = curve.second_half_rmse = curve.rmse;  // both stretches agree
  return curve;
}

TEST(MostImproved, TakesTheCameraWhoseRmseFallsMost) {
  // Camera 3 falls 10% to an interior minimum, camera 5 20% to an end.
  const std::vector<OffsetCurve> curves = {Curve(3, {12.0, 9.0, 10.0, 11.0, 12.0}),
                                           Curve(5, {8.0, 9.0, 10.0, 11.0, 12.0}),
                                           Curve(6, {11.0, 10.5, 10.0, 10.5, 11.0})};
  const std::optional<CameraToMend> mend = MostImproved(curves);
  ASSERT_TRUE(mend.has_value());
  EXPECT_EQ(mend->curve, 1u);
  EXPECT_DOUBLE_EQ(mend->shift_s, -0.02);  // the end where its lowest lies
  EXPECT_DOUBLE_EQ(mend->fall, 0.2);
  const std::optional<CameraToMend> interior = MostImproved({curves[0], curves[2]});
  ASSERT_TRUE(interior.has_value());
  EXPECT_EQ(interior->curve, 0u);
  EXPECT_DOUBLE_EQ(interior->shift_s, *curves[0].best_shift_s);
  EXPECT_NEAR(interior->fall, 0.1, 1e-12);
  // Lowest at shift 0 everywhere, or no shift 0: nothing to mend.
  EXPECT_FALSE(MostImproved({curves[2]}).has_value());
  OffsetCurve without_zero = curves[0];
  without_zero.shifts_s = {-0.03, -0.02, -0.01, 0.01, 0.02};
  EXPECT_FALSE(MostImproved({without_zero}).has_value());
  // A fall one half of the pairs does not show is left alone.
  OffsetCurve one_half = curves[1];
  one_half.second_half_rmse = {12.0, 11.0, 10.0, 11.0, 12.0};
  const std::optional<CameraToMend> other = MostImproved({curves[0], one_half});
  ASSERT_TRUE(other.has_value());
  EXPECT_EQ(other->curve, 0u);
  one_half.first_half_rmse = {12.0, 11.0, 10.0, 9.0, 12.0};  // lowest on the other side
  one_half.second_half_rmse = one_half.rmse;
  EXPECT_EQ(MostImproved({curves[0], one_half})->curve, 0u);
}

TEST(WithTimeOffsetShifted, MovesOnlyThatCamera) {
  Rig rig;
  rig.cameras.resize(3);
  rig.cameras[0].time_offset_s = -0.01;
  rig.cameras[1].time_offset_s = -0.03;
  const Rig shifted = WithTimeOffsetShifted(rig, 1, 0.02);
  EXPECT_DOUBLE_EQ(shifted.cameras[0].time_offset_s, -0.01);
  EXPECT_DOUBLE_EQ(shifted.cameras[1].time_offset_s, -0.01);
  EXPECT_DOUBLE_EQ(shifted.cameras[2].time_offset_s, 0.0);
  EXPECT_THROW(WithTimeOffsetShifted(rig, 3, 0.01), InputError);
  EXPECT_THROW(WithTimeOffsetShifted(rig, -1, 0.01), InputError);
}

}  // namespace
}  // namespace pdlvo
