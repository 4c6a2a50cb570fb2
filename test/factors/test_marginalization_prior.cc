#include "factors/marginalization_prior.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "common/errors.h"
#include "geometry/pose_manifold.h"
#include "testing/random_pose.h"

namespace pdlvo {
namespace {

using Pose = MarginalizationPrior::Pose;

// A random PSD matrix of size n with the given null-space dimension.
Eigen::MatrixXd RandomPsd(std::mt19937& rng, int n, int nullity, Eigen::MatrixXd* null_space) {
  std::normal_distribution<double> N(0, 1);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n * n; ++i) A.data()[i] = N(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s[i] = i < nullity ? 0.0 : 0.5 + std::abs(N(rng)) * 10;
  *null_space = Q.leftCols(nullity);
  return Q * s.asDiagonal() * Q.transpose();
}

struct PriorCase {
  Eigen::MatrixXd H, null_space;
  Eigen::VectorXd g;
  std::vector<Pose> x0;
  std::unique_ptr<MarginalizationPrior> prior;
};

PriorCase MakeCase(std::mt19937& rng, int blocks, int nullity) {
  PriorCase c;
  c.H = RandomPsd(rng, 6 * blocks, nullity, &c.null_space);
  // g in the range of H (the part in the null space is dropped by design).
  std::normal_distribution<double> N(0, 1);
  Eigen::VectorXd z(6 * blocks);
  for (int i = 0; i < z.size(); ++i) z[i] = N(rng);
  c.g = c.H * z;
  std::vector<int> ids;
  for (int i = 0; i < blocks; ++i) {
    c.x0.push_back(PoseToVector(testing::RandomPose(rng, 3.0)));
    ids.push_back(10 + i);
  }
  c.prior = MarginalizationPrior::FromInformation(c.H, c.g, ids, c.x0);
  return c;
}

Eigen::VectorXd Evaluate(const MarginalizationPrior& prior, const std::vector<Pose>& x) {
  std::vector<const double*> params;
  for (const Pose& p : x) params.push_back(p.data());
  Eigen::VectorXd r(prior.rank());
  prior.Evaluate(params.data(), r.data(), nullptr);
  return r;
}

TEST(MarginalizationPrior, CostIsTheQuadraticModel) {
  std::mt19937 rng(1);
  PriorCase c = MakeCase(rng, 3, 6);
  EXPECT_EQ(c.prior->rank(), 12);
  EXPECT_EQ(c.prior->keyframe_ids(), (std::vector<int>{10, 11, 12}));
  const Eigen::VectorXd r_at_x0 = Evaluate(*c.prior, c.x0);
  const PoseManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd dx(18);
    std::vector<Pose> x(3);
    for (int i = 0; i < 3; ++i) {
      dx.segment<6>(6 * i) << testing::RandomVector3(rng, 0.3), testing::RandomVector3(rng, 0.2);
      manifold.Plus(c.x0[i].data(), dx.data() + 6 * i, x[i].data());
    }
    // 1/2 |r(x)|^2 - 1/2 |r(x0)|^2 == 1/2 dx^T H dx + g^T dx.
    const double lhs = 0.5 * Evaluate(*c.prior, x).squaredNorm() - 0.5 * r_at_x0.squaredNorm();
    const double rhs = 0.5 * dx.dot(c.H * dx) + c.g.dot(dx);
    EXPECT_NEAR(lhs, rhs, 1e-9 * std::max(1.0, std::abs(rhs)));
  }
}

TEST(MarginalizationPrior, KeepsTheNullSpace) {
  std::mt19937 rng(2);
  PriorCase c = MakeCase(rng, 2, 4);
  EXPECT_EQ(c.prior->rank(), 8);
  // Moving along H's null space changes no residual.
  EXPECT_LT((c.prior->J0() * c.null_space).norm(), 1e-9);
  EXPECT_LT((c.prior->J0().transpose() * c.prior->J0() - c.H).norm(), 1e-9 * c.H.norm());
  EXPECT_LT((c.prior->J0().transpose() * c.prior->r0() - c.g).norm(), 1e-9 * c.g.norm());
}

TEST(MarginalizationPrior, JacobianIsJ0TimesMinusJacobianAtX0AndPassesTheGradientChecker) {
  std::mt19937 rng(3);
  PriorCase c = MakeCase(rng, 2, 3);
  const int m = c.prior->rank();
  // At x0: J_i = J0_i * MinusJacobian(x0_i).
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> J(2, Eigen::MatrixXd(m, 7));
  double* jac[2] = {J[0].data(), J[1].data()};
  const double* params[2] = {c.x0[0].data(), c.x0[1].data()};
  Eigen::VectorXd r(m);
  c.prior->Evaluate(params, r.data(), jac);
  for (int i = 0; i < 2; ++i) {
    const Eigen::MatrixXd expected = c.prior->J0().middleCols<6>(6 * i) * PoseManifold::MinusJacobianAt(c.x0[i].data());
    EXPECT_LT((J[i] - expected).norm(), 1e-12 * expected.norm());
  }
  // Away from x0 the exact Jacobian (with J_r^-1) matches numeric differences.
  const PoseManifold manifold;
  std::vector<const ceres::Manifold*> manifolds = {&manifold, &manifold};
  const ceres::GradientChecker checker(c.prior.get(), &manifolds, ceres::NumericDiffOptions());
  std::vector<Pose> x(2);
  for (int i = 0; i < 2; ++i) {
    Vector6d d;
    d << testing::RandomVector3(rng, 0.5), testing::RandomVector3(rng, 0.4);
    manifold.Plus(c.x0[i].data(), d.data(), x[i].data());
  }
  const double* px[2] = {x[0].data(), x[1].data()};
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(px, 1e-7, &results)) << results.error_log;
}

TEST(MarginalizationPrior, ThresholdIsRelativeToTheLargestEigenvalue) {
  // A photometric-scale H (1e8) whose null direction holds round-off (1e-3):
  // that direction must be dropped like an exact zero.
  std::mt19937 rng(5);
  Eigen::MatrixXd null_space;
  Eigen::MatrixXd H = 1e8 * RandomPsd(rng, 12, 6, &null_space);
  H += 1e-3 * null_space * null_space.transpose();
  const std::vector<Pose> x0(2, PoseToVector(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(MarginalizationPrior::FromInformation(H, Eigen::VectorXd::Zero(12), {1, 2}, x0)->rank(), 6);
}

TEST(MarginalizationPrior, NegatedQuaternionIsTheSamePose) {
  std::mt19937 rng(6);
  PriorCase c = MakeCase(rng, 2, 0);
  std::vector<Pose> x = c.x0;
  const PoseManifold manifold;
  Vector6d d;
  d << 0.1, -0.2, 0.05, 0.02, 0.03, -0.01;
  manifold.Plus(c.x0[1].data(), d.data(), x[1].data());
  const Eigen::VectorXd r = Evaluate(*c.prior, x);
  std::vector<Pose> flipped = x;
  flipped[1].tail<4>() *= -1.0;
  EXPECT_LT((Evaluate(*c.prior, flipped) - r).norm(), 1e-9 * r.norm());
  const PoseManifold m;
  std::vector<const ceres::Manifold*> manifolds = {&m, &m};
  const ceres::GradientChecker checker(c.prior.get(), &manifolds, ceres::NumericDiffOptions());
  const double* px[2] = {flipped[0].data(), flipped[1].data()};
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(px, 1e-7, &results)) << results.error_log;
}

TEST(MarginalizationPrior, RejectsInconsistentInput) {
  std::mt19937 rng(4);
  Eigen::MatrixXd null_space;
  const Eigen::MatrixXd H = RandomPsd(rng, 12, 0, &null_space);
  const std::vector<Pose> x0(2, PoseToVector(Eigen::Isometry3d::Identity()));
  EXPECT_THROW(MarginalizationPrior::FromInformation(H, Eigen::VectorXd::Zero(6), {1, 2}, x0), InputError);
  EXPECT_THROW(MarginalizationPrior::FromInformation(H, Eigen::VectorXd::Zero(12), {1}, x0), InputError);
  Eigen::MatrixXd bad = H;
  bad(0, 0) = NAN;
  EXPECT_THROW(MarginalizationPrior::FromInformation(bad, Eigen::VectorXd::Zero(12), {1, 2}, x0), InputError);
}

}  // namespace
}  // namespace pdlvo
