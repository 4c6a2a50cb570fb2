#include "geometry/xyz_rpy_pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pdlvo {
namespace {

// NCLT's ssc_to_homo, entry by entry (degrees).
Eigen::Matrix4d NcltSscToHomo(const Vector6d& ssc) {
  const double d = M_PI / 180.0;
  const double sr = std::sin(d * ssc[3]), cr = std::cos(d * ssc[3]);
  const double sp = std::sin(d * ssc[4]), cp = std::cos(d * ssc[4]);
  const double sh = std::sin(d * ssc[5]), ch = std::cos(d * ssc[5]);
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  H(0, 0) = ch * cp;
  H(0, 1) = -sh * cr + ch * sp * sr;
  H(0, 2) = sh * sr + ch * sp * cr;
  H(1, 0) = sh * cp;
  H(1, 1) = ch * cr + sh * sp * sr;
  H(1, 2) = -ch * sr + sh * sp * cr;
  H(2, 0) = -sp;
  H(2, 1) = cp * sr;
  H(2, 2) = cp * cr;
  H.block<3, 1>(0, 3) = ssc.head<3>();
  H(3, 3) = 1.0;
  return H;
}

Vector6d Ssc(double x, double y, double z, double r, double p, double h) {
  Vector6d v;
  v << x, y, z, r, p, h;
  return v;
}

TEST(XyzRpyPose, MatchesNcltFormula) {
  const Vector6d x_body_lb3 = Ssc(0.035, 0.002, -1.23, -179.93, -0.23, 0.50);
  EXPECT_LT((XyzRpyDegreesToIsometry(x_body_lb3).matrix() - NcltSscToHomo(x_body_lb3)).cwiseAbs().maxCoeff(), 1e-14);
  // A real NCLT camera extrinsic (x_lb3_c5), close to gimbal lock.
  const Vector6d x_lb3_c5 = Ssc(0.041862, -0.001905, -0.000212, 160.868615, 89.914152, 160.619894);
  EXPECT_LT((XyzRpyDegreesToIsometry(x_lb3_c5).matrix() - NcltSscToHomo(x_lb3_c5)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(XyzRpyPose, AxisConventions) {
  // Pure yaw of 90 degrees maps x to y.
  const Eigen::Isometry3d T = XyzRpyDegreesToIsometry(Ssc(1, 2, 3, 0, 0, 90));
  EXPECT_LT((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((T.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  // Pure roll of 90 degrees maps y to z; pure pitch of 90 degrees maps z to x.
  EXPECT_LT((RpyRotation(M_PI / 2, 0, 0) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((RpyRotation(0, M_PI / 2, 0) * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-15);
}

TEST(XyzRpyPose, RoundTripRandom) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), half(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3),
      pos(-50, 50);
  for (int i = 0; i < 1000; ++i) {
    const Vector6d x = Ssc(pos(rng), pos(rng), pos(rng), angle(rng), half(rng), angle(rng));
    const Vector6d back = IsometryToXyzRpy(XyzRpyToIsometry(x));
    EXPECT_LT((back - x).cwiseAbs().maxCoeff(), 1e-9) << x.transpose() << " -> " << back.transpose();
    const Vector6d back_deg = IsometryToXyzRpyDegrees(XyzRpyDegreesToIsometry(x * 1.0));
    EXPECT_LT((XyzRpyDegreesToIsometry(back_deg).matrix() - XyzRpyDegreesToIsometry(x).matrix()).cwiseAbs().maxCoeff(),
              1e-12);
  }
}

TEST(XyzRpyPose, GimbalLockKeepsTheRotation) {
  for (double pitch : {90.0, -90.0}) {
    const Eigen::Isometry3d T = XyzRpyDegreesToIsometry(Ssc(0, 0, 0, 30, pitch, -50));
    const Vector6d x = IsometryToXyzRpyDegrees(T);
    EXPECT_NEAR(x[4], pitch, 1e-9);
    EXPECT_LT((XyzRpyDegreesToIsometry(x).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Near the lock (as NCLT's raw cameras are) the rotation still comes back accurately.
  const Eigen::Isometry3d near = XyzRpyDegreesToIsometry(Ssc(0, 0, 0, -138.449751, 89.703877, -66.518051));
  EXPECT_LT((XyzRpyDegreesToIsometry(IsometryToXyzRpyDegrees(near)).matrix() - near.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace pdlvo
