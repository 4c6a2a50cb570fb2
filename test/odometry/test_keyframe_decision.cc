#include "odometry/keyframe_decision.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pdlvo {
namespace {

// Four 90-degree cameras looking along body +x, +y, -x, -y (body: x forward,
// y left, z up; camera: z forward, x right, y down).
Rig FourCameraRig() {
  Rig rig;
  for (int k = 0; k < 4; ++k) {
    const double yaw = k * M_PI / 2.0;
    Eigen::Matrix3d R_body_cam;
    R_body_cam.col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0.0);
    R_body_cam.col(1) = Eigen::Vector3d(0.0, 0.0, -1.0);
    R_body_cam.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    RigCamera camera;
    camera.intrinsics.width = 200;
    camera.intrinsics.height = 100;
    camera.intrinsics.fx = camera.intrinsics.fy = 100.0;
    camera.intrinsics.cx = 99.5;
    camera.intrinsics.cy = 49.5;
    Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();
    T_body_cam.linear() = R_body_cam;
    T_body_cam.translation() = 0.1 * R_body_cam.col(2);
    camera.T_cam_body = T_body_cam.inverse();
    rig.cameras.push_back(camera);
  }
  return rig;
}

// A grid of points at `depth` over the image of `camera`.
std::vector<DepthPoint> GridPoints(int camera, double depth) {
  std::vector<DepthPoint> points;
  for (int v = 10; v < 100; v += 20) {
    for (int u = 10; u < 200; u += 20) {
      DepthPoint p;
      p.camera = camera;
      p.pixel = Eigen::Vector2d(u, v);
      p.depth = depth;
      points.push_back(p);
    }
  }
  return points;
}

Eigen::Isometry3d Yaw(double degrees) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

KeyframeCues Cues(const Rig& rig, const std::vector<DepthPoint>& points, const Eigen::Isometry3d& T_cur_kf,
                  bool cross_view) {
  return MeasureKeyframeCues(rig, points, T_cur_kf, cross_view, {}, {}, Eigen::MatrixXi());
}

TEST(KeyframeCues, NoMotionNoFlowEverythingVisible) {
  const Rig rig = FourCameraRig();
  const KeyframeCues cues = Cues(rig, GridPoints(0, 8.0), Eigen::Isometry3d::Identity(), true);
  EXPECT_EQ(cues.flow_t, 0.0);
  EXPECT_EQ(cues.flow_rt, 0.0);
  EXPECT_EQ(cues.visible_fraction, 1.0);
  EXPECT_EQ(cues.log_brightness, 0.0);
}

TEST(KeyframeCues, ForwardMotionFlowsAsThePinholeModelSays) {
  const Rig rig = FourCameraRig();
  const std::vector<DepthPoint> points = GridPoints(0, 8.0);
  // The body moved 2 m forward: the keyframe's points are 2 m closer to the
  // forward camera, and the current body sees them 2 m further back.
  Eigen::Isometry3d T_cur_kf = Eigen::Isometry3d::Identity();
  T_cur_kf.translation() = Eigen::Vector3d(-2.0, 0.0, 0.0);
  double sum = 0.0;
  int inside = 0;
  for (const DepthPoint& p : points) {
    const PinholeCamera& K = rig.cameras[0].intrinsics;
    const Eigen::Vector2d centred(p.pixel.x() - K.cx, p.pixel.y() - K.cy);
    // Depth 8 -> 6: the offset from the principal point grows by 8 / 6.
    const Eigen::Vector2d shift = centred * (8.0 / 6.0 - 1.0);
    // As DSO, the flow counts the points that stay inside the image.
    if (!K.IsInside(p.pixel + shift)) continue;
    sum += (shift / 300.0).squaredNorm();  // over width + height
    ++inside;
  }
  ASSERT_GT(inside, 10);
  ASSERT_LT(inside, static_cast<int>(points.size()));
  const double expected = std::sqrt(sum / inside);
  KeyframeCues cues = Cues(rig, points, T_cur_kf, true);
  EXPECT_NEAR(cues.flow_t, expected, 1e-12);
  EXPECT_NEAR(cues.flow_rt, cues.flow_t, 1e-12);  // no rotation
  // The grid's outer points left the forward image; those at its sides
  // entered a side camera, which only cross-view pairs see.
  const double stayed = static_cast<double>(inside) / points.size();
  EXPECT_NEAR(Cues(rig, points, T_cur_kf, false).visible_fraction, stayed, 1e-12);
  EXPECT_GT(cues.visible_fraction, stayed + 0.1);
  EXPECT_LT(cues.visible_fraction, 1.0);  // those above and below left every image
  // The farther the points, the smaller the flow.
  EXPECT_LT(Cues(rig, GridPoints(0, 30.0), T_cur_kf, true).flow_t, 0.3 * cues.flow_t);
}

TEST(KeyframeCues, RotationFlowsOnlyWithRotation) {
  const Rig rig = FourCameraRig();
  const std::vector<DepthPoint> points = GridPoints(1, 10.0);
  const KeyframeCues small = Cues(rig, points, Yaw(5.0), true);
  // The cameras sit 0.1 m off the body's centre, so a yaw moves them a little.
  EXPECT_LT(small.flow_t, 1e-12);
  // 5 degrees at 100 px per radian shift a pixel by about 8.7 px of 300.
  EXPECT_NEAR(small.flow_rt, 100.0 * 5.0 * M_PI / 180.0 / 300.0, 0.01);
  EXPECT_EQ(small.visible_fraction, 1.0);
}

TEST(KeyframeCues, PointsTurnedIntoAnotherCameraStayVisibleOnlyWithCrossViewPairs) {
  const Rig rig = FourCameraRig();
  const std::vector<DepthPoint> points = GridPoints(0, 10.0);
  // 60 degrees: most of the forward camera's points move into a side camera.
  const KeyframeCues cross = Cues(rig, points, Yaw(60.0), true);
  const KeyframeCues same = Cues(rig, points, Yaw(60.0), false);
  EXPECT_GT(cross.visible_fraction, 0.9);
  EXPECT_LT(same.visible_fraction, 0.5);
  // With cameras 0 and 2 in use, points turned into camera 1 or 3 are lost.
  const KeyframeCues two = MeasureKeyframeCues(rig, points, Yaw(60.0), true, {0, 2}, {}, Eigen::MatrixXi());
  EXPECT_LT(two.visible_fraction, 0.5);
}

TEST(KeyframeCues, BrightnessIsTheSameCameraPairsGainWeightedByResiduals) {
  const Rig rig = FourCameraRig();
  std::vector<std::vector<Brightness>> brightness(4, std::vector<Brightness>(4));
  Eigen::MatrixXi residuals = Eigen::MatrixXi::Zero(4, 4);
  brightness[0][0].a = std::exp(0.2);
  residuals(0, 0) = 300;
  brightness[1][1].a = std::exp(-0.1);
  residuals(1, 1) = 100;
  brightness[0][1].a = 5.0;  // a cross-view pair: not counted
  residuals(0, 1) = 1000;
  brightness[2][2].a = 3.0;  // no residuals: not estimated
  const KeyframeCues cues =
      MeasureKeyframeCues(rig, GridPoints(0, 8.0), Eigen::Isometry3d::Identity(), true, {}, brightness, residuals);
  EXPECT_NEAR(cues.log_brightness, (300 * 0.2 + 100 * 0.1) / 400.0, 1e-12);
}

TEST(KeyframeDecision, EachCriterionAloneMakesAKeyframe) {
  KeyframeCriteria criteria;
  criteria.flow_t_weight = 20.0;
  criteria.flow_rt_weight = 10.0;
  criteria.brightness_weight = 2.0;
  const KeyframeCues still;
  EXPECT_FALSE(NeedsKeyframe(still, 0.9, 1, criteria));
  KeyframeCues cues;
  cues.flow_t = 0.04;  // 20 x 0.04 = 0.8
  EXPECT_FALSE(NeedsKeyframe(cues, 0.9, 1, criteria));
  cues.flow_rt = 0.03;  // + 0.3
  EXPECT_NEAR(KeyframeScore(cues, criteria), 1.1, 1e-12);
  EXPECT_TRUE(NeedsKeyframe(cues, 0.9, 1, criteria));
  cues = still;
  cues.log_brightness = 0.6;
  EXPECT_TRUE(NeedsKeyframe(cues, 0.9, 1, criteria));
  cues = still;
  cues.visible_fraction = criteria.min_visible_fraction - 0.01;
  EXPECT_TRUE(NeedsKeyframe(cues, 0.9, 1, criteria));
  EXPECT_TRUE(NeedsKeyframe(still, criteria.min_inlier_fraction - 0.01, 1, criteria));
  EXPECT_TRUE(NeedsKeyframe(still, 0.9, criteria.max_gap, criteria));
  EXPECT_FALSE(NeedsKeyframe(still, 0.9, criteria.max_gap - 1, criteria));
}

}  // namespace
}  // namespace pdlvo
