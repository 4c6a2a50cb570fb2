#include "geometry/pose_manifold.h"

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include <random>

#include "testing/random_pose.h"

namespace pdlvo {
namespace {

using ceres::Vector;
using namespace ceres;  // the matchers of EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD

Vector RandomAmbient(std::mt19937& rng, bool negative_w) {
  Vector x(7);
  Eigen::Map<Eigen::Matrix<double, 7, 1>>(x.data()) = PoseToVector(testing::RandomPose(rng, 3.0));
  if (negative_w == (x[6] > 0)) x.tail<4>() *= -1.0;
  return x;
}

TEST(PoseManifold, CeresInvariantsHold) {
  std::mt19937 rng(11);
  const PoseManifold manifold;
  for (int trial = 0; trial < 40; ++trial) {
    const Vector x = RandomAmbient(rng, trial % 2 == 0);
    const Vector y = RandomAmbient(rng, trial % 3 == 0);
    Vector delta(6);
    delta << testing::RandomVector3(rng, 1.0), testing::RandomVector3(rng, 0.6);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
  }
}

TEST(PoseManifold, PlusIsRightMultiplicationByExp) {
  std::mt19937 rng(12);
  const PoseManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d T = testing::RandomPose(rng, 2.0);
    Vector6d delta;
    delta << testing::RandomVector3(rng, 1.0), testing::RandomVector3(rng, 1.0);
    const auto x = PoseToVector(T);
    double out[7];
    manifold.Plus(x.data(), delta.data(), out);
    const Eigen::Isometry3d expected = T * SE3Exp(delta);
    EXPECT_LT((PoseFromArray(out).matrix() - expected.matrix()).norm(), 1e-12);
    // Minus inverts it: Log(T^-1 * T Exp(delta)) == delta.
    double back[6];
    manifold.Minus(out, x.data(), back);
    EXPECT_LT((Eigen::Map<Vector6d>(back) - delta).norm(), 1e-11);
  }
}

TEST(PoseManifold, LiftedJacobianGivesTheTangentJacobianBack) {
  // docs/design.md 3: J_ambient = J_tangent * MinusJacobian(x) makes Ceres'
  // J_ambient * PlusJacobian(x) equal J_tangent.
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const auto x = PoseToVector(testing::RandomPose(rng));
    const Eigen::Matrix<double, 8, 6> J_tangent = Eigen::Matrix<double, 8, 6>::Random();
    const Eigen::Matrix<double, 8, 7> J_ambient = J_tangent * PoseManifold::MinusJacobianAt(x.data());
    EXPECT_LT((J_ambient * PoseManifold::PlusJacobianAt(x.data()) - J_tangent).norm(), 1e-13);
    // The block-structured lift computes the same product.
    const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
    EXPECT_LT((PoseManifold::Lift<8>(J_tangent, q.toRotationMatrix(), q) - J_ambient).norm(), 1e-13);
  }
}

}  // namespace
}  // namespace pdlvo
