#include "camera/pinhole_camera.h"

#include <gtest/gtest.h>

#include <random>

namespace pdlvo {
namespace {

PinholeCamera TestCamera() {
  PinholeCamera c;
  c.width = 616;
  c.height = 808;
  c.fx = 207.6;
  c.fy = 210.2;
  c.cx = 307.9;
  c.cy = 403.8;
  return c;
}

TEST(PinholeCamera, ProjectsAKnownPoint) {
  const PinholeCamera c = TestCamera();
  const Eigen::Vector2d uv = c.Project(Eigen::Vector3d(1.0, -0.5, 2.0));
  EXPECT_DOUBLE_EQ(uv.x(), 207.6 * 0.5 + 307.9);
  EXPECT_DOUBLE_EQ(uv.y(), 210.2 * -0.25 + 403.8);
}

TEST(PinholeCamera, UnprojectInvertsProjectWithDepthAsZ) {
  const PinholeCamera c = TestCamera();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 615), v(0, 807), d(0.5, 80);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d uv(u(rng), v(rng));
    const double depth = d(rng);
    const Eigen::Vector3d p = c.Unproject(uv, depth);
    EXPECT_DOUBLE_EQ(p.z(), depth);
    EXPECT_LT((c.Project(p) - uv).norm(), 1e-10);
  }
}

TEST(PinholeCamera, ProjectJacobianMatchesNumericDifferences) {
  const PinholeCamera c = TestCamera();
  const Eigen::Vector3d p(0.3, -1.2, 4.5);
  const Eigen::Matrix<double, 2, 3> J = c.ProjectJacobian(p);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    const Eigen::Vector2d numeric = (c.Project<double>(p + d) - c.Project<double>(p - d)) / (2 * h);
    EXPECT_LT((J.col(k) - numeric).norm(), 1e-7);
  }
}

TEST(PinholeCamera, LevelsFollowThePixelCentreConvention) {
  const PinholeCamera c = TestCamera();
  const PinholeCamera c2 = c.AtLevel(2);
  EXPECT_EQ(c2.width, 154);
  EXPECT_EQ(c2.height, 202);
  EXPECT_DOUBLE_EQ(c2.fx, c.fx / 4);
  EXPECT_DOUBLE_EQ(c2.cx, (c.cx + 0.5) / 4 - 0.5);
  // A 3D point lands on the level-k pixel that corresponds to its level-0 pixel.
  const Eigen::Vector3d p(0.7, 0.2, 3.0);
  const Eigen::Vector2d uv0 = c.Project(p);
  EXPECT_LT((c2.Project(p) - PinholeCamera::ToLevel(uv0, 2)).norm(), 1e-12);
  EXPECT_LT((PinholeCamera::FromLevel(PinholeCamera::ToLevel(uv0, 3), 3) - uv0).norm(), 1e-12);
  // Level-1 pixel 0 is the average of level-0 pixels 0 and 1: its centre is 0.5.
  EXPECT_DOUBLE_EQ(PinholeCamera::FromLevel(Eigen::Vector2d(0, 0), 1).x(), 0.5);
}

TEST(PinholeCamera, InsideTestHonoursTheBorder) {
  const PinholeCamera c = TestCamera();
  EXPECT_TRUE(c.IsInside({0.0, 0.0}));
  EXPECT_TRUE(c.IsInside({615.0, 807.0}));
  EXPECT_FALSE(c.IsInside({615.01, 10.0}));
  EXPECT_FALSE(c.IsInside({-0.01, 10.0}));
  EXPECT_FALSE(c.IsInside({1.5, 10.0}, 2.0));
  EXPECT_TRUE(c.IsInside({2.0, 10.0}, 2.0));
}

}  // namespace
}  // namespace pdlvo
