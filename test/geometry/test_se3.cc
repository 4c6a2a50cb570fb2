#include "geometry/se3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/trajectory.h"
#include "testing/random_pose.h"

namespace pdlvo {
namespace {

using testing::RandomVector3;

// Rotation vectors of a given angle in random directions.
Eigen::Vector3d RandomRotationVector(std::mt19937& rng, double angle) {
  return angle * RandomVector3(rng, 1.0).normalized();
}

TEST(SO3, HatIsCrossProduct) {
  std::mt19937 rng(1);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d a = RandomVector3(rng, 1.0), b = RandomVector3(rng, 1.0);
    EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 1e-15);
    EXPECT_LT((Vee(Hat(a)) - a).norm(), 1e-15);
  }
}

TEST(SO3, ExpMatchesAngleAxis) {
  std::mt19937 rng(2);
  for (double angle : {0.0, 1e-9, 1e-5, 0.3, 1.0, 3.0, M_PI - 1e-6}) {
    const Eigen::Vector3d phi = RandomRotationVector(rng, angle);
    const Eigen::Matrix3d expected =
        angle == 0.0 ? Eigen::Matrix3d::Identity()
                     : Eigen::AngleAxisd(angle, phi.normalized()).toRotationMatrix();
    EXPECT_LT((SO3Exp(phi) - expected).norm(), 1e-14) << "angle " << angle;
  }
}

TEST(SO3, LogExpRoundTripIncludingNearZeroAndPi) {
  std::mt19937 rng(3);
  for (double angle : {0.0, 1e-12, 1e-8, 1e-5, 1e-3, 0.5, 2.0, 3.0, M_PI - 1e-4, M_PI - 1e-7}) {
    for (int i = 0; i < 10; ++i) {
      const Eigen::Vector3d phi = RandomRotationVector(rng, angle);
      const Eigen::Vector3d back = SO3Log(SO3Exp(phi));
      // Near pi the error is limited by the conditioning of R -> axis.
      const double tol = angle > 3.0 ? 1e-7 : 1e-12;
      EXPECT_LT((back - phi).norm(), tol) << "angle " << angle;
      EXPECT_LT((SO3Exp(back) - SO3Exp(phi)).norm(), 1e-12);
    }
  }
}

TEST(SO3, LogAtExactlyPiGivesAnAngleOfPi) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d phi = SO3Log(R);
  EXPECT_NEAR(phi.norm(), M_PI, 1e-9);
  EXPECT_LT((SO3Exp(phi) - R).norm(), 1e-9);
}

TEST(SO3, QuaternionLogKeepsTheSign) {
  std::mt19937 rng(4);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q = testing::RandomQuaternion(rng);
    const Eigen::Quaterniond back = SO3ExpQuaternion(QuaternionLog(q));
    EXPECT_LT((back.coeffs() - q.coeffs()).norm(), 1e-12);
    const Eigen::Quaterniond neg(-q.coeffs());
    EXPECT_LT((SO3ExpQuaternion(QuaternionLog(neg)).coeffs() - neg.coeffs()).norm(), 1e-12);
  }
  const Eigen::Quaterniond minus_identity(-1, 0, 0, 0);
  EXPECT_LT((SO3ExpQuaternion(QuaternionLog(minus_identity)).coeffs() - minus_identity.coeffs()).norm(),
            1e-12);
}

// Numeric right Jacobian: column k of d Log(Exp(phi)^-1 Exp(phi + h e_k)) / h.
Eigen::Matrix3d NumericSO3RightJacobian(const Eigen::Vector3d& phi) {
  const double h = 1e-6;
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    const Eigen::Vector3d plus = SO3Log(SO3Exp(phi).transpose() * SO3Exp(phi + d));
    const Eigen::Vector3d minus = SO3Log(SO3Exp(phi).transpose() * SO3Exp(phi - d));
    J.col(k) = (plus - minus) / (2 * h);
  }
  return J;
}

TEST(SO3, JacobiansMatchNumericDifferences) {
  std::mt19937 rng(5);
  for (double angle : {0.0, 1e-6, 1e-3, 0.7, 2.5}) {
    const Eigen::Vector3d phi = RandomRotationVector(rng, angle);
    const Eigen::Matrix3d Jr = SO3RightJacobian(phi);
    EXPECT_LT((Jr - NumericSO3RightJacobian(phi)).norm(), 1e-8) << "angle " << angle;
    EXPECT_LT((SO3LeftJacobian(phi) - SO3RightJacobian(-phi)).norm(), 1e-15);
    EXPECT_LT((SO3RightJacobianInverse(phi) * Jr - Eigen::Matrix3d::Identity()).norm(), 1e-10);
    EXPECT_LT((SO3LeftJacobianInverse(phi) * SO3LeftJacobian(phi) - Eigen::Matrix3d::Identity()).norm(),
              1e-10);
  }
}

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(6);
  for (double angle : {0.0, 1e-9, 1e-5, 0.4, 2.0, M_PI - 1e-5}) {
    for (int i = 0; i < 10; ++i) {
      Vector6d xi;
      xi.head<3>() = RandomVector3(rng, 2.0);
      xi.tail<3>() = RandomRotationVector(rng, angle);
      const Vector6d back = SE3Log(SE3Exp(xi));
      const double tol = angle > 3.0 ? 1e-6 : 1e-11;
      EXPECT_LT((back - xi).norm(), tol) << "angle " << angle;
    }
  }
}

TEST(SE3, ExpOfPureTranslationAndPureRotation) {
  Vector6d xi = Vector6d::Zero();
  xi.head<3>() << 1, 2, 3;
  EXPECT_LT((SE3Exp(xi).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
  EXPECT_LT((SE3Exp(xi).linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // A rotation of pi/2 about z with rho = [1, 0, 0] moves along the arc: J_l rho.
  xi << 1, 0, 0, 0, 0, M_PI / 2;
  const Eigen::Vector3d t = SE3Exp(xi).translation();
  EXPECT_NEAR(t.x(), 2.0 / M_PI, 1e-14);
  EXPECT_NEAR(t.y(), 2.0 / M_PI, 1e-14);
}

TEST(SE3, AdjointConjugatesExp) {
  std::mt19937 rng(7);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Isometry3d T = testing::RandomPose(rng);
    Vector6d xi;
    xi << RandomVector3(rng, 1.0), RandomVector3(rng, 0.5);
    const Eigen::Isometry3d lhs = T * SE3Exp(xi) * T.inverse();
    const Eigen::Isometry3d rhs = SE3Exp(SE3Adjoint(T) * xi);
    EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-12);
  }
}

Matrix6d NumericSE3RightJacobian(const Vector6d& xi) {
  const double h = 1e-6;
  Matrix6d J;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d[k] = h;
    const Vector6d plus = SE3Log(SE3Exp(xi).inverse() * SE3Exp(xi + d));
    const Vector6d minus = SE3Log(SE3Exp(xi).inverse() * SE3Exp(xi - d));
    J.col(k) = (plus - minus) / (2 * h);
  }
  return J;
}

TEST(SE3, JacobiansMatchNumericDifferences) {
  std::mt19937 rng(8);
  for (double angle : {0.0, 1e-6, 1e-3, 0.7, 2.5}) {
    Vector6d xi;
    xi << RandomVector3(rng, 1.5), RandomRotationVector(rng, angle);
    const Matrix6d Jr = SE3RightJacobian(xi);
    EXPECT_LT((Jr - NumericSE3RightJacobian(xi)).norm(), 1e-7) << "angle " << angle;
    EXPECT_LT((SE3RightJacobianInverse(xi) * Jr - Matrix6d::Identity()).norm(), 1e-10);
    EXPECT_LT((SE3LeftJacobian(xi) - SE3Adjoint(SE3Exp(xi)) * Jr).norm(), 1e-10);
  }
}

TEST(Pose, ArrayRoundTripInStorageOrder) {
  const double x[7] = {1, 2, 3, 0, 0, std::sin(0.25), std::cos(0.25)};  // 0.5 rad about z
  const Eigen::Isometry3d T = PoseFromArray(x);
  EXPECT_LT((T.linear() - Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm(),
            1e-15);
  EXPECT_EQ(T.translation(), Eigen::Vector3d(1, 2, 3));
  double y[7];
  PoseToArray(T, y);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(x[i], y[i], 1e-15);
}

// The twist between two stamped poses moves the first onto the second in the
// time between them, in the body frame; without time passing there is none.
TEST(SE3, TwistBetweenStampedPosesMovesOneOntoTheOther) {
  const Eigen::Isometry3d T_w_a = MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.1, -0.3, 0.7)),
                                               Eigen::Vector3d(1.0, 2.0, -0.5));
  Vector6d xi;
  xi << 1.5, -0.2, 0.1, 0.05, -0.4, 0.3;
  const StampedPose a{10.0, T_w_a}, b{10.25, T_w_a * SE3Exp(0.25 * xi)};
  EXPECT_LT((TwistBetween(a, b) - xi).norm(), 1e-12);
  EXPECT_EQ(TwistBetween(b, a), Vector6d::Zero());
  EXPECT_EQ(TwistBetween(a, a), Vector6d::Zero());
}

}  // namespace
}  // namespace pdlvo
