#include "factors/square_root_batch.h"

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>
#include <gtest/gtest.h>

#include <random>

#include "factors/loss_factory.h"
#include "geometry/pose_manifold.h"
#include "testing/photometric_fixture.h"

namespace pdlvo {
namespace {

using testing::RandomMotion;
using testing::RandomObservation;
using testing::TestScene;

std::vector<PhotometricObservation<8>> Observations(std::mt19937& rng, const TestScene& scene,
                                                    const Eigen::Isometry3d& T, int count) {
  std::vector<PhotometricObservation<8>> out;
  // Same camera or the next one (adjacent cameras overlap).
  for (int i = 0; i < count; ++i)
    out.push_back(RandomObservation<8>(rng, scene, i % 5, (i + i / 5 % 2) % 5, T, DsoPattern8()));
  return out;
}

// What Ceres' solver sees of a problem: cost, gradient and Gauss-Newton
// matrix J^T J, all in the tangent space of the manifold.
struct System {
  double cost = 0.0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd H;
};

System Evaluate(ceres::Problem& problem) {
  System out;
  std::vector<double> gradient;
  ceres::CRSMatrix crs;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &out.cost, nullptr, &gradient, &crs);
  out.gradient = Eigen::Map<Eigen::VectorXd>(gradient.data(), gradient.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  out.H = J.transpose() * J;
  return out;
}

void ExpectSameSystem(const System& a, const System& b, const std::string& what) {
  EXPECT_NEAR(a.cost, b.cost, 1e-12 * a.cost) << what;
  ASSERT_EQ(a.gradient.size(), b.gradient.size()) << what;
  EXPECT_LE((a.gradient - b.gradient).norm(), 1e-9 * a.gradient.norm()) << what;
  EXPECT_LE((a.H - b.H).norm(), 1e-9 * a.H.norm()) << what;
}

ceres::Problem::Options NotOwning() {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

// One batch gives Ceres the cost, gradient and Gauss-Newton matrix of one
// Ceres block per observation with the loss attached, for every loss.
TEST(SquareRootBatch, TrackingSystemEqualsOneBlockPerObservationForEveryLoss) {
  const TestScene scene;
  std::mt19937 rng(3);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 40);
  // A little off the pose the points were made from; host intensities are
  // random, so the residuals span the quadratic and the robust zones.
  const auto x0 = PoseToVector(T * SE3Exp((Vector6d() << 0.01, -0.02, 0.01, 0.004, -0.003, 0.002).finished()));
  std::vector<TrackingResidual<8>> members(observations.begin(), observations.end());
  PoseManifold manifold;
  for (const std::string& name : LossNames()) {
    const auto loss = MakeLoss(name, 9.0, 8);
    auto x = x0, y = x0;
    ceres::Problem per_block(NotOwning()), batched(NotOwning());
    per_block.AddParameterBlock(x.data(), 7, &manifold);
    for (const auto& obs : observations)
      per_block.AddResidualBlock(MakeTrackingFactor<8>(obs).release(), loss.get(), x.data());
    batched.AddParameterBlock(y.data(), 7, &manifold);
    batched.AddResidualBlock(new SquareRootBatch<TrackingResidual<8>>(members, loss.get()), nullptr, y.data());
    const System a = Evaluate(per_block), b = Evaluate(batched);
    ExpectSameSystem(a, b, name);
    // The loss really acts on these residuals (not all in the quadratic zone).
    if (name != "trivial") {
      ceres::Problem plain(NotOwning());
      auto z = x0;
      plain.AddParameterBlock(z.data(), 7, &manifold);
      for (const auto& obs : observations) plain.AddResidualBlock(MakeTrackingFactor<8>(obs).release(), nullptr, z.data());
      EXPECT_LT(a.cost, 0.5 * Evaluate(plain).cost) << name;
    }
  }
}

// A loss that grows faster than the square (rho'' > 0): none of the factory's
// does, and with it Ceres' corrector takes its curvature branch. With
// `report_curvature` false it claims rho'' = 0 (same rho and rho').
class SteepeningLoss final : public ceres::LossFunction {
 public:
  explicit SteepeningLoss(bool report_curvature) : report_curvature_(report_curvature) {}
  void Evaluate(double s, double rho[3]) const override {
    constexpr double c = 1e-4;
    rho[0] = s + c * s * s;
    rho[1] = 1.0 + 2.0 * c * s;
    rho[2] = report_curvature_ ? 2.0 * c : 0.0;
  }

 private:
  bool report_curvature_;
};

TEST(SquareRootBatch, CurvatureOfTheLossIsCorrectedAsCeresDoes) {
  const TestScene scene;
  std::mt19937 rng(8);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 40);
  const auto x0 = PoseToVector(T * SE3Exp((Vector6d() << 0.02, -0.01, 0.01, 0.003, 0.002, -0.004).finished()));
  SteepeningLoss loss(true), flat(false);
  PoseManifold manifold;
  const auto per_block_system = [&](ceres::LossFunction* l) {
    auto x = x0;
    ceres::Problem problem(NotOwning());
    problem.AddParameterBlock(x.data(), 7, &manifold);
    for (const auto& obs : observations) problem.AddResidualBlock(MakeTrackingFactor<8>(obs).release(), l, x.data());
    return Evaluate(problem);
  };
  auto y = x0;
  ceres::Problem batched(NotOwning());
  batched.AddParameterBlock(y.data(), 7, &manifold);
  batched.AddResidualBlock(
      new SquareRootBatch<TrackingResidual<8>>(
          std::vector<TrackingResidual<8>>(observations.begin(), observations.end()), &loss),
      nullptr, y.data());
  const System a = per_block_system(&loss), b = Evaluate(batched);
  ExpectSameSystem(a, b, "steepening loss");
  // The curvature matters for these residuals: ignoring it changes the
  // Gauss-Newton matrix far beyond the tolerance above.
  EXPECT_GT((per_block_system(&flat).H - a.H).norm(), 1e-3 * a.H.norm());
}

// The BA form, with the host pose held constant as the gauge keyframe is:
// the batch must serve the free block alone.
TEST(SquareRootBatch, BASystemEqualsOneBlockPerObservationAlsoWithAConstantBlock) {
  const TestScene scene;
  std::mt19937 rng(4);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 30);
  const Eigen::Isometry3d T_w_bk = testing::RandomPose(rng, 2.0);
  const auto xk0 = PoseToVector(T_w_bk);
  const auto xf0 = PoseToVector(T_w_bk * T.inverse() * SE3Exp((Vector6d() << 0.02, 0, -0.01, 0, 0.003, 0).finished()));
  std::vector<BAResidual<8>> members(observations.begin(), observations.end());
  PoseManifold manifold;
  const auto loss = MakeLoss("huber", 9.0, 8);
  for (const bool host_constant : {false, true}) {
    auto xk = xk0, xf = xf0, yk = xk0, yf = xf0;
    ceres::Problem per_block(NotOwning()), batched(NotOwning());
    per_block.AddParameterBlock(xk.data(), 7, &manifold);
    per_block.AddParameterBlock(xf.data(), 7, &manifold);
    for (const auto& obs : observations)
      per_block.AddResidualBlock(MakeBAFactor<8>(obs).release(), loss.get(), xk.data(), xf.data());
    batched.AddParameterBlock(yk.data(), 7, &manifold);
    batched.AddParameterBlock(yf.data(), 7, &manifold);
    batched.AddResidualBlock(new SquareRootBatch<BAResidual<8>>(members, loss.get()), nullptr, yk.data(), yf.data());
    if (host_constant) {
      per_block.SetParameterBlockConstant(xk.data());
      batched.SetParameterBlockConstant(yk.data());
    }
    const System a = Evaluate(per_block), b = Evaluate(batched);
    ASSERT_EQ(a.gradient.size(), 12);  // a constant block's entries are zero
    ExpectSameSystem(a, b, host_constant ? "host constant" : "both free");
  }
}

// A batch's robustified system at x: c, H and g.
template <typename Member>
struct NormalSystem {
  static constexpr int kD = 6 * Member::kNumPoses;
  double c = 0.0;
  Eigen::Matrix<double, kD, kD> H;
  Eigen::Matrix<double, kD, 1> g;
};

// From the copy NormalEquations runs on this processor, or from the portable one.
template <typename Member>
NormalSystem<Member> SystemOf(const SquareRootBatch<Member>& batch, const PoseEvaluation* x, bool portable = false) {
  NormalSystem<Member> out;
  out.c = portable ? batch.PortableNormalEquations(x, &out.H, &out.g) : batch.NormalEquations(x, &out.H, &out.g);
  return out;
}

template <typename Member>
void ExpectSameNormalSystem(const NormalSystem<Member>& a, const NormalSystem<Member>& b) {
  ASSERT_GT(b.c, 0.0);
  EXPECT_NEAR(a.c, b.c, 1e-12 * b.c);
  EXPECT_LE((a.H - b.H).norm(), 1e-12 * b.H.norm());
  EXPECT_LE((a.g - b.g).norm(), 1e-12 * b.g.norm());
}

// The copy NormalEquations runs on this processor (the AVX2/FMA one where
// there is one) and the portable copy form the same system, tracking and BA.
template <typename Member>
void ExpectBothCopiesAgree(const std::vector<PhotometricObservation<8>>& observations,
                           const std::array<PoseEvaluation, Member::kNumPoses>& x) {
  const auto loss = MakeLoss("huber", 9.0, 8);
  const SquareRootBatch<Member> batch(std::vector<Member>(observations.begin(), observations.end()), loss.get());
  ExpectSameNormalSystem(SystemOf(batch, x.data()), SystemOf(batch, x.data(), true));
}

TEST(SquareRootBatch, ProcessorSpecificAndPortableCopiesAgree) {
  const TestScene scene;
  std::mt19937 rng(9);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 40);
  const auto x = PoseToVector(T * SE3Exp((Vector6d() << 0.01, -0.02, 0.01, 0.004, -0.003, 0.002).finished()));
  ExpectBothCopiesAgree<TrackingResidual<8>>(observations, {PoseEvaluation(x.data())});
  const Eigen::Isometry3d T_w_bk = testing::RandomPose(rng, 2.0);
  const auto xk = PoseToVector(T_w_bk);
  const auto xf = PoseToVector(T_w_bk * T.inverse() * SE3Exp((Vector6d() << 0.02, 0, -0.01, 0, 0.003, 0).finished()));
  ExpectBothCopiesAgree<BAResidual<8>>(observations, {PoseEvaluation(xk.data()), PoseEvaluation(xf.data())});
}

// The factory's Huber loss is evaluated inline; ceres::HuberLoss, the same
// function, goes through its virtual call: both give the same system.
TEST(SquareRootBatch, InlineHuberEqualsCeresHuberThroughItsVirtualCall) {
  const TestScene scene;
  std::mt19937 rng(12);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 40);
  const std::vector<TrackingResidual<8>> members(observations.begin(), observations.end());
  const auto inline_huber = MakeLoss("huber", 9.0, 8);
  const ceres::HuberLoss ceres_huber(9.0 * std::sqrt(8.0));
  const SquareRootBatch<TrackingResidual<8>> a(members, inline_huber.get()), b(members, &ceres_huber);
  // Far enough from T that some members are beyond the kink.
  const auto x = PoseToVector(T * SE3Exp((Vector6d() << 0.04, -0.03, 0.02, 0.01, -0.008, 0.006).finished()));
  const PoseEvaluation pose(x.data());
  const NormalSystem<TrackingResidual<8>> inline_system = SystemOf(a, &pose), virtual_system = SystemOf(b, &pose);
  double plain = 0.0;  // the cost without a loss: larger where members are beyond the kink
  for (const TrackingResidual<8>& m : members) {
    double r[8];
    m.Evaluate(m.MakeFrame(&pose), r, nullptr);
    for (double v : r) plain += v * v;
  }
  ASSERT_LT(virtual_system.c, plain * (1.0 - 1e-6));
  ExpectSameNormalSystem(inline_system, virtual_system);
}

// The batch keeps the system it formed last: asked at a new point, it must
// form the system there, and a lookup at the same point must give what a
// fresh batch gives.
TEST(SquareRootBatch, KeptSystemServesOnlyTheSamePoint) {
  const TestScene scene;
  std::mt19937 rng(6);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 20);
  const std::vector<TrackingResidual<8>> members(observations.begin(), observations.end());
  const auto loss = MakeLoss("huber", 9.0, 8);
  const auto x1 = PoseToVector(T * SE3Exp((Vector6d() << 0.01, 0, 0, 0, 0.002, 0).finished()));
  const auto x2 = PoseToVector(T * SE3Exp((Vector6d() << -0.02, 0.01, 0, 0.003, 0, 0).finished()));
  constexpr int kRows = 7;  // 6 + 1
  const auto evaluate = [](const ceres::CostFunction& f, const Eigen::Matrix<double, 7, 1>& x, bool jacobian) {
    const double* parameters[1] = {x.data()};
    Eigen::Matrix<double, kRows, 1> r;
    Eigen::Matrix<double, kRows, 7, Eigen::RowMajor> J;
    double* jacobians[1] = {J.data()};
    EXPECT_TRUE(f.Evaluate(parameters, r.data(), jacobian ? jacobians : nullptr));
    return std::make_pair(r, J);
  };
  const SquareRootBatch<TrackingResidual<8>> kept(members, loss.get());
  const SquareRootBatch<TrackingResidual<8>> fresh1(members, loss.get()), fresh2(members, loss.get());
  const double cost1 = evaluate(kept, x1, false).first.squaredNorm();
  EXPECT_EQ(cost1, evaluate(fresh1, x1, false).first.squaredNorm());
  // Now the Jacobian at another point: not the system of x1.
  const auto at2 = evaluate(kept, x2, true), expected2 = evaluate(fresh2, x2, true);
  EXPECT_EQ(at2.first, expected2.first);
  EXPECT_EQ(at2.second, expected2.second);
  EXPECT_NE(at2.first.squaredNorm(), cost1);
  // And the cost at x2, from the kept system, is the norm of that residual
  // (to rounding: the Jacobian form splits it over 7 entries).
  const double cost2 = expected2.first.squaredNorm();
  EXPECT_NEAR(evaluate(kept, x2, false).first.squaredNorm(), cost2, 1e-12 * cost2);
}

// Without a loss the system is the plain least-squares one.
TEST(SquareRootBatch, WithoutLossIsPlainLeastSquares) {
  const TestScene scene;
  std::mt19937 rng(5);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 12);
  std::vector<TrackingResidual<8>> members(observations.begin(), observations.end());
  auto x = PoseToVector(T), y = x;
  PoseManifold manifold;
  ceres::Problem per_block(NotOwning()), batched(NotOwning());
  per_block.AddParameterBlock(x.data(), 7, &manifold);
  for (const auto& obs : observations) per_block.AddResidualBlock(MakeTrackingFactor<8>(obs).release(), nullptr, x.data());
  batched.AddParameterBlock(y.data(), 7, &manifold);
  batched.AddResidualBlock(new SquareRootBatch<TrackingResidual<8>>(members, nullptr), nullptr, y.data());
  ExpectSameSystem(Evaluate(per_block), Evaluate(batched), "no loss");
}

// One or two members see at most 2 or 4 of the pose's 6 directions: H is
// singular, its Cholesky factor unusable, and the batch must fall back to
// the eigen-decomposition and still give Ceres the per-block system (with
// many members, as above, it takes the Cholesky factor).
TEST(SquareRootBatch, RankDeficientTrackingSystemEqualsOneBlockPerObservation) {
  const TestScene scene;
  std::mt19937 rng(8);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto loss = MakeLoss("huber", 9.0, 8);
  PoseManifold manifold;
  for (int count : {1, 2}) {
    const auto observations = Observations(rng, scene, T, count);
    auto x = PoseToVector(T * SE3Exp((Vector6d() << 0.01, 0, -0.01, 0, 0.002, 0).finished())), y = x;
    ceres::Problem per_block(NotOwning()), batched(NotOwning());
    per_block.AddParameterBlock(x.data(), 7, &manifold);
    for (const auto& obs : observations)
      per_block.AddResidualBlock(MakeTrackingFactor<8>(obs).release(), loss.get(), x.data());
    batched.AddParameterBlock(y.data(), 7, &manifold);
    batched.AddResidualBlock(
        new SquareRootBatch<TrackingResidual<8>>(
            std::vector<TrackingResidual<8>>(observations.begin(), observations.end()), loss.get()),
        nullptr, y.data());
    const System a = Evaluate(per_block), b = Evaluate(batched);
    ASSERT_GT(a.cost, 0.0);
    ExpectSameSystem(a, b, std::to_string(count) + " member(s)");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(b.H);
    EXPECT_LT(eigen.eigenvalues()[0], 1e-9 * eigen.eigenvalues().maxCoeff()) << "H is singular";
  }
}

// Candidate steps are judged by the residual-only evaluation: its norm is
// the same cost.
TEST(SquareRootBatch, ResidualsWithoutJacobiansCarryTheSameCost) {
  const TestScene scene;
  std::mt19937 rng(6);
  const Eigen::Isometry3d T = RandomMotion(rng);
  const auto observations = Observations(rng, scene, T, 20);
  const auto loss = MakeLoss("cauchy", 9.0, 8);
  const SquareRootBatch<TrackingResidual<8>> batch(
      std::vector<TrackingResidual<8>>(observations.begin(), observations.end()), loss.get());
  ASSERT_EQ(batch.num_residuals(), 7);
  ASSERT_EQ(batch.num_members(), 20);
  const auto x = PoseToVector(T * SE3Exp((Vector6d() << 0.03, 0, 0, 0, 0.01, 0).finished()));
  const double* params[1] = {x.data()};
  Eigen::Matrix<double, 7, 1> r_only, r_full;
  Eigen::Matrix<double, 7, 7, Eigen::RowMajor> J;
  double* jac[1] = {J.data()};
  ASSERT_TRUE(batch.Evaluate(params, r_only.data(), nullptr));
  ASSERT_TRUE(batch.Evaluate(params, r_full.data(), jac));
  EXPECT_NEAR(r_only.squaredNorm(), r_full.squaredNorm(), 1e-12 * r_full.squaredNorm());
  EXPECT_GT(r_full.squaredNorm(), 0.0);
}

}  // namespace
}  // namespace pdlvo
