#include "factors/photometric_factor.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <random>

#include "geometry/pose_manifold.h"
#include "testing/photometric_fixture.h"
#include "testing/random_pose.h"

namespace pdlvo {
namespace {

using testing::BilinearImage;
using testing::RandomMotion;
using testing::RandomObservation;
using testing::TestScene;
using testing::kHeight;
using testing::kWidth;
using testing::Camera;

// Tangent Jacobian of an ambient one: J * PlusJacobian(x).
template <int N>
Eigen::Matrix<double, N, 6> Tangent(const Eigen::Matrix<double, N, 7, Eigen::RowMajor>& J, const double* x) {
  return J * PoseManifold::PlusJacobianAt(x);
}

// The warp of obs's pattern at the motion T_bf_bk.
template <int N>
Eigen::Matrix2d WarpAt(const PhotometricObservation<N>& obs, const Eigen::Isometry3d& T_bf_bk) {
  const Eigen::Matrix3d R = obs.T_targetcam_body.linear() * T_bf_bk.linear() * obs.T_hostcam_body.linear().transpose();
  const Eigen::Vector3d p_cl = obs.T_targetcam_body * (T_bf_bk * obs.HostPointInBody());
  return PatternWarp(obs.host_camera, obs.host_depth, R, obs.target_camera, p_cl);
}

template <int N>
void CompareTracking(int host_cam, int target_cam, const Pattern<N>& pattern, bool warp = false) {
  const TestScene scene;
  std::mt19937 rng(100 * host_cam + target_cam + N);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Isometry3d T = RandomMotion(rng);
    auto obs = RandomObservation<N>(rng, scene, host_cam, target_cam, T, pattern);
    if (warp) obs.WarpPattern(WarpAt(obs, T));
    const auto analytic = MakeTrackingFactor<N>(obs, Differentiation::kAnalytic);
    const auto automatic = MakeTrackingFactor<N>(obs, Differentiation::kAutomatic);
    // Evaluate near, not at, the pose the point was made from.
    const auto x = PoseToVector(T * SE3Exp((Vector6d() << testing::RandomVector3(rng, 0.01),
                                            testing::RandomVector3(rng, 0.005)).finished()));
    const double* params[1] = {x.data()};
    Eigen::Matrix<double, N, 1> r_a, r_b;
    Eigen::Matrix<double, N, 7, Eigen::RowMajor> J_a, J_b;
    double* jac_a[1] = {J_a.data()};
    double* jac_b[1] = {J_b.data()};
    ASSERT_TRUE(analytic->Evaluate(params, r_a.data(), jac_a));
    ASSERT_TRUE(automatic->Evaluate(params, r_b.data(), jac_b));
    EXPECT_LT((r_a - r_b).cwiseAbs().maxCoeff(), 1e-10);
    if (r_a[0] == obs.OutsideResidual(0)) continue;
    const Eigen::Matrix<double, N, 6> Ta = Tangent<N>(J_a, x.data()), Tb = Tangent<N>(J_b, x.data());
    EXPECT_LT((Ta - Tb).norm(), 1e-6 * std::max(1.0, Tb.norm())) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 250);  // the states were mostly inside the image
}

template <int N>
void CompareBA(int host_cam, int target_cam, const Pattern<N>& pattern) {
  const TestScene scene;
  std::mt19937 rng(1000 + 100 * host_cam + target_cam + N);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Isometry3d T_w_bk = testing::RandomPose(rng, 5.0);
    const Eigen::Isometry3d T_bf_bk = RandomMotion(rng);
    const Eigen::Isometry3d T_w_bf = T_w_bk * T_bf_bk.inverse();
    const auto obs = RandomObservation<N>(rng, scene, host_cam, target_cam, T_bf_bk, pattern);
    const auto analytic = MakeBAFactor<N>(obs, Differentiation::kAnalytic);
    const auto automatic = MakeBAFactor<N>(obs, Differentiation::kAutomatic);
    const auto xk = PoseToVector(T_w_bk), xf = PoseToVector(T_w_bf);
    const double* params[2] = {xk.data(), xf.data()};
    Eigen::Matrix<double, N, 1> r_a, r_b;
    Eigen::Matrix<double, N, 7, Eigen::RowMajor> Jk_a, Jf_a, Jk_b, Jf_b;
    double* jac_a[2] = {Jk_a.data(), Jf_a.data()};
    double* jac_b[2] = {Jk_b.data(), Jf_b.data()};
    ASSERT_TRUE(analytic->Evaluate(params, r_a.data(), jac_a));
    ASSERT_TRUE(automatic->Evaluate(params, r_b.data(), jac_b));
    EXPECT_LT((r_a - r_b).cwiseAbs().maxCoeff(), 1e-9);
    if (r_a[0] == obs.OutsideResidual(0)) continue;
    const auto Tk_a = Tangent<N>(Jk_a, xk.data()), Tk_b = Tangent<N>(Jk_b, xk.data());
    const auto Tf_a = Tangent<N>(Jf_a, xf.data()), Tf_b = Tangent<N>(Jf_b, xf.data());
    EXPECT_LT((Tk_a - Tk_b).norm(), 1e-6 * std::max(1.0, Tk_b.norm())) << "trial " << trial;
    EXPECT_LT((Tf_a - Tf_b).norm(), 1e-6 * std::max(1.0, Tf_b.norm())) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 250);
}

TEST(PhotometricFactor, TrackingAnalyticMatchesAutodiffSameCamera8) { CompareTracking<8>(0, 0, DsoPattern8()); }
TEST(PhotometricFactor, TrackingAnalyticMatchesAutodiffCrossCamera8) { CompareTracking<8>(0, 1, DsoPattern8()); }
TEST(PhotometricFactor, TrackingAnalyticMatchesAutodiffSameCamera1) { CompareTracking<1>(2, 2, SinglePixelPattern()); }
TEST(PhotometricFactor, TrackingAnalyticMatchesAutodiffCrossCamera1) { CompareTracking<1>(3, 2, SinglePixelPattern()); }
TEST(PhotometricFactor, TrackingAnalyticMatchesAutodiffWarpedCrossCamera8) {
  CompareTracking<8>(0, 1, DsoPattern8(), true);
}
TEST(PhotometricFactor, TrackingAnalyticMatchesAutodiffWarpedSameCamera8) {
  CompareTracking<8>(3, 3, DsoPattern8(), true);
}

// A o is where the host pixel u + o, at the host depth, lands in the target
// (to first order in o).
TEST(PhotometricFactor, PatternWarpMapsHostPixelsIntoTheTarget) {
  const TestScene scene;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = RandomMotion(rng);
    const int host = trial % 5, target = (host + (trial / 5) % 2) % 5;  // the same or the next camera
    const auto obs = RandomObservation<8>(rng, scene, host, target, T, DsoPattern8());
    const Eigen::Matrix2d A = WarpAt(obs, T);
    const auto target_pixel = [&](const Eigen::Vector2d& host_pixel) {
      const Eigen::Vector3d p_b = obs.T_hostcam_body.inverse() * obs.host_camera.Unproject(host_pixel, obs.host_depth);
      return Eigen::Vector2d(obs.target_camera.Project(Eigen::Vector3d(obs.T_targetcam_body * (T * p_b))));
    };
    for (const Eigen::Vector2i& o : DsoPattern8()) {
      if (o.isZero()) continue;
      // Central differences: exact to third order.
      const Eigen::Vector2d small = 1e-4 * o.cast<double>();
      const Eigen::Vector2d moved = 0.5 * (target_pixel(obs.host_pixel + small) - target_pixel(obs.host_pixel - small));
      EXPECT_LT((moved - A * small).norm(), 1e-5 * (A * small).norm()) << trial;
    }
    // Within one camera and without motion, A is the identity.
    if (host == target) {
      const auto same = RandomObservation<8>(rng, scene, 0, 0, Eigen::Isometry3d::Identity(), DsoPattern8());
      EXPECT_LT((WarpAt(same, Eigen::Isometry3d::Identity()) - Eigen::Matrix2d::Identity()).norm(), 1e-9);
    }
  }
}

TEST(PhotometricFactor, BAAnalyticMatchesAutodiffSameCamera8) { CompareBA<8>(1, 1, DsoPattern8()); }
TEST(PhotometricFactor, BAAnalyticMatchesAutodiffCrossCamera8) { CompareBA<8>(4, 0, DsoPattern8()); }
TEST(PhotometricFactor, BAAnalyticMatchesAutodiffSameCamera1) { CompareBA<1>(0, 0, SinglePixelPattern()); }
TEST(PhotometricFactor, BAAnalyticMatchesAutodiffCrossCamera1) { CompareBA<1>(1, 2, SinglePixelPattern()); }

// The checker differentiates with Ridders' method, whose steps span many cells
// of a piecewise-bilinear image and so cross its kinks; on a bilinear image
// the interpolant is smooth everywhere (up to float rounding of the pixels,
// hence the 1e-4 tolerance).
// First-estimate Jacobians (BAResidual with first estimates): at the first
// estimates they are the plain Jacobians; moved from them, the residuals are
// the current ones, and the Jacobians are blind to moving host and target as
// one from the first estimates (the gauge a prior linearised there keeps),
// where the plain ones are not.
TEST(PhotometricFactor, FirstEstimateJacobiansKeepTheGaugeOfTheFirstEstimates) {
  constexpr int N = 8;
  const TestScene scene;
  std::mt19937 rng(77);
  int compared = 0;
  double plain_gauge = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d T_w_bk = testing::RandomPose(rng, 5.0);
    const Eigen::Isometry3d T_bf_bk = RandomMotion(rng);
    const Eigen::Isometry3d T_w_bf = T_w_bk * T_bf_bk.inverse();
    const auto obs = RandomObservation<N>(rng, scene, 0, 1, T_bf_bk, DsoPattern8());
    const auto xk0 = PoseToVector(T_w_bk), xf0 = PoseToVector(T_w_bf);
    const PhotometricBAFactor<N> plain(obs);
    const PhotometricBAFactor<N> first(obs, std::array<const double*, 2>{xk0.data(), xf0.data()});
    const auto evaluate = [](const ceres::CostFunction& f, const double* xk, const double* xf,
                             Eigen::Matrix<double, N, 1>* r, Eigen::Matrix<double, N, 6>* Jk,
                             Eigen::Matrix<double, N, 6>* Jf) {
      const double* params[2] = {xk, xf};
      Eigen::Matrix<double, N, 7, Eigen::RowMajor> Ak, Af;
      double* jac[2] = {Ak.data(), Af.data()};
      EXPECT_TRUE(f.Evaluate(params, r->data(), jac));
      *Jk = Tangent<N>(Ak, xk);
      *Jf = Tangent<N>(Af, xf);
    };
    Eigen::Matrix<double, N, 1> r_plain, r_first;
    Eigen::Matrix<double, N, 6> Jk_plain, Jf_plain, Jk_first, Jf_first;
    evaluate(plain, xk0.data(), xf0.data(), &r_plain, &Jk_plain, &Jf_plain);
    evaluate(first, xk0.data(), xf0.data(), &r_first, &Jk_first, &Jf_first);
    if (r_plain[0] == obs.OutsideResidual(0)) continue;
    EXPECT_EQ(r_first, r_plain);
    EXPECT_LT((Jk_first - Jk_plain).norm() + (Jf_first - Jf_plain).norm(), 1e-12 * Jk_plain.norm());
    // Both poses moved their own way (centimetres, tenths of a degree).
    const auto move = [&rng](const Eigen::Matrix<double, 7, 1>& x) {
      return PoseToVector(PoseFromArray(x.data()) *
                          SE3Exp((Vector6d() << testing::RandomVector3(rng, 0.02), testing::RandomVector3(rng, 0.004))
                                     .finished()));
    };
    const auto xk = move(xk0), xf = move(xf0);
    evaluate(plain, xk.data(), xf.data(), &r_plain, &Jk_plain, &Jf_plain);
    evaluate(first, xk.data(), xf.data(), &r_first, &Jk_first, &Jf_first);
    if (r_plain[0] == obs.OutsideResidual(0)) continue;
    EXPECT_EQ(r_first, r_plain);
    // The world moved by Exp(xi) from the first estimates: delta_k = Ad(T_k0^-1) xi.
    const Eigen::Matrix<double, 6, 6> Ak = SE3Adjoint(T_w_bk.inverse()), Af = SE3Adjoint(T_w_bf.inverse());
    const double scale = (Jk_plain * Ak).norm() + (Jf_plain * Af).norm();
    EXPECT_LT((Jk_first * Ak + Jf_first * Af).norm(), 1e-9 * scale) << "trial " << trial;
    plain_gauge = std::max(plain_gauge, (Jk_plain * Ak + Jf_plain * Af).norm() / scale);
    ++compared;
  }
  EXPECT_GT(compared, 70);
  EXPECT_GT(plain_gauge, 1e-4);  // the plain Jacobians see x0's gauge once the poses moved
}

ceres::NumericDiffOptions SmallStepOptions() {
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-4;
  return options;
}

TEST(PhotometricFactor, GradientCheckerPassesWithThePoseManifold) {
  const TestScene scene(BilinearImage());
  std::mt19937 rng(7);
  const PoseManifold manifold;
  int probed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Isometry3d T = RandomMotion(rng);
    const auto obs = RandomObservation<8>(rng, scene, trial % 5, (trial % 5 + trial % 2) % 5, T, DsoPattern8());
    const auto x = PoseToVector(T);
    // Tracking form.
    {
      const auto factor = MakeTrackingFactor<8>(obs);
      std::vector<const ceres::Manifold*> manifolds = {&manifold};
      const ceres::GradientChecker checker(factor.get(), &manifolds, SmallStepOptions());
      ceres::GradientChecker::ProbeResults results;
      const double* params[1] = {x.data()};
      if (checker.Probe(params, 1e-4, &results)) {
        ++probed;
      } else {
        ADD_FAILURE() << results.error_log;
      }
    }
    // BA form, host at a random pose.
    {
      const Eigen::Isometry3d T_w_bk = testing::RandomPose(rng, 3.0);
      const auto xk = PoseToVector(T_w_bk), xf = PoseToVector(T_w_bk * T.inverse());
      const auto factor = MakeBAFactor<8>(obs);
      std::vector<const ceres::Manifold*> manifolds = {&manifold, &manifold};
      const ceres::GradientChecker checker(factor.get(), &manifolds, SmallStepOptions());
      ceres::GradientChecker::ProbeResults results;
      const double* params[2] = {xk.data(), xf.data()};
      EXPECT_TRUE(checker.Probe(params, 1e-4, &results)) << results.error_log;
    }
  }
  EXPECT_EQ(probed, 40);
}

TEST(PhotometricFactor, HandComputedCase) {
  // Camera = body frame, image I(u, v) = u. A point at the principal point,
  // depth 10, seen after the body moved by t = (1, 0, 0) (p_bf = p_bk + t),
  // lands at u' = cx + fx * 1 / 10 = 79.5 + 11 = 90.5, v' = cy.
  ImageF ramp(kHeight, kWidth);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) ramp(v, u) = static_cast<float>(u);
  const ImageSampler sampler(ramp);
  PhotometricObservation<8> obs;
  obs.host_camera = obs.target_camera = Camera();
  obs.host_pixel = Eigen::Vector2d(79.5, 59.5);
  obs.host_depth = 10.0;
  obs.target_image = &sampler;
  obs.offsets = DsoPattern8();
  for (int m = 0; m < 8; ++m) obs.host_intensities[m] = 50.0 + m;
  obs.a = 2.0;
  obs.b = 3.0;
  const double x[7] = {1, 0, 0, 0, 0, 0, 1};
  const double* params[1] = {x};
  double r[8];
  ASSERT_TRUE(MakeTrackingFactor<8>(obs)->Evaluate(params, r, nullptr));
  for (int m = 0; m < 8; ++m) {
    const double expected = (90.5 + obs.offsets[m].x()) - (2.0 * (50.0 + m) + 3.0);
    EXPECT_NEAR(r[m], expected, 1e-9) << m;
  }
}

// Weights scale each pattern pixel's residual and Jacobian row, inside the
// image and outside it, and nothing else.
TEST(PhotometricFactor, WeightsScaleEachPixelsResidualAndJacobianRow) {
  const TestScene scene;
  std::mt19937 rng(77);
  int inside = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = RandomMotion(rng);
    auto unit = RandomObservation<8>(rng, scene, trial % 5, (trial + 1) % 5, T, DsoPattern8());
    unit.weights = PhotometricObservation<8>::UnitWeights();
    auto weighted = unit;
    for (int m = 0; m < 8; ++m) weighted.weights[m] = 0.1 * (m + 1);
    // Every fifth trial far off the pose, where the point leaves the image.
    const Eigen::Isometry3d at = trial % 5 == 0 ? MakeIsometry(Eigen::Quaterniond::Identity(),
                                                                Eigen::Vector3d(0, 0, -50)) * T
                                                : T;
    const auto x = PoseToVector(at);
    const double* params[1] = {x.data()};
    Eigen::Matrix<double, 8, 1> r1, rw;
    Eigen::Matrix<double, 8, 7, Eigen::RowMajor> J1, Jw;
    double* j1[1] = {J1.data()};
    double* jw[1] = {Jw.data()};
    ASSERT_TRUE(MakeTrackingFactor<8>(unit)->Evaluate(params, r1.data(), j1));
    ASSERT_TRUE(MakeTrackingFactor<8>(weighted)->Evaluate(params, rw.data(), jw));
    for (int m = 0; m < 8; ++m) {
      EXPECT_NEAR(rw[m], weighted.weights[m] * r1[m], 1e-12 * std::max(1.0, std::abs(r1[m]))) << trial << " " << m;
      EXPECT_LT((Jw.row(m) - weighted.weights[m] * J1.row(m)).norm(), 1e-12 * std::max(1.0, J1.row(m).norm()));
      EXPECT_DOUBLE_EQ(weighted.OutsideResidual(m), weighted.weights[m] * unit.OutsideResidual(m));
    }
    inside += J1.norm() > 0.0;
  }
  EXPECT_GT(inside, 30);
  EXPECT_LT(inside, 50);  // the far-off trials were outside
}

TEST(PhotometricFactor, TrackingEqualsBAWithHostIdentityAndTargetInverse) {
  // T_bf_bk = T_w_bf^-1 T_w_bk: with T_w_bk = I, T_w_bf = T_cur_kf^-1.
  const TestScene scene;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d T = RandomMotion(rng);
    const auto obs = RandomObservation<8>(rng, scene, trial % 5, (trial + 1) % 5, T, DsoPattern8());
    const auto x = PoseToVector(T), xk = PoseToVector(Eigen::Isometry3d::Identity()),
               xf = PoseToVector(T.inverse());
    const double* p1[1] = {x.data()};
    const double* p2[2] = {xk.data(), xf.data()};
    double r1[8], r2[8];
    MakeTrackingFactor<8>(obs)->Evaluate(p1, r1, nullptr);
    MakeBAFactor<8>(obs)->Evaluate(p2, r2, nullptr);
    for (int m = 0; m < 8; ++m) EXPECT_NEAR(r1[m], r2[m], 1e-9);
  }
}

TEST(PhotometricFactor, LeavingTheImageCannotLowerTheCost) {
  const TestScene scene;
  std::mt19937 rng(10);
  const auto obs = RandomObservation<8>(rng, scene, 0, 0, Eigen::Isometry3d::Identity(), DsoPattern8());
  const auto factor = MakeTrackingFactor<8>(obs);
  double worst_inside = 0.0;
  bool left = false;
  // Slide the body sideways until the point leaves the image.
  for (double shift = 0.0; shift < 30.0; shift += 0.05) {
    const double x[7] = {0, shift, 0, 0, 0, 0, 1};  // body y is camera 0's -x
    const double* params[1] = {x};
    double r[8];
    Eigen::Matrix<double, 8, 7, Eigen::RowMajor> J;
    double* jac[1] = {J.data()};
    factor->Evaluate(params, r, jac);
    const double cost = Eigen::Map<Eigen::Matrix<double, 8, 1>>(r).squaredNorm();
    if (r[0] == obs.OutsideResidual(0)) {
      left = true;
      EXPECT_EQ(J.norm(), 0.0);
      EXPECT_GE(cost, worst_inside);
      for (int m = 0; m < 8; ++m) EXPECT_EQ(r[m], obs.OutsideResidual(m));
    } else {
      worst_inside = std::max(worst_inside, cost);
    }
  }
  EXPECT_TRUE(left);
  // Behind the camera too.
  const double behind[7] = {0, 0, 0, 0, 1, 0, 0};  // 180 degrees about y
  const double* params[1] = {behind};
  double r[8];
  factor->Evaluate(params, r, nullptr);
  EXPECT_EQ(r[0], obs.OutsideResidual(0));
}

TEST(PhotometricFactor, OutsideResidualBoundsEveryInsideResidualUnderBrightnessChange) {
  // a * h + b above 255 against a black target: |r| = 310 inside; outside must
  // not be cheaper.
  const TestScene black(ImageF(kHeight, kWidth, 0.0f));
  const TestScene white(ImageF(kHeight, kWidth, 255.0f));
  std::mt19937 rng(12);
  for (const TestScene* scene : {&black, &white}) {
    auto obs = RandomObservation<1>(rng, *scene, 0, 0, Eigen::Isometry3d::Identity(), SinglePixelPattern());
    for (double h : {0.0, 250.0}) {
      for (double a : {0.5, 1.2}) {
        for (double b : {-30.0, 10.0}) {
          obs.host_intensities[0] = h;
          obs.a = a;
          obs.b = b;
          const double x[7] = {0, 0, 0, 0, 0, 0, 1};
          const double* params[1] = {x};
          double inside;
          MakeTrackingFactor<1>(obs)->Evaluate(params, &inside, nullptr);
          EXPECT_GE(obs.OutsideResidual(0), std::abs(inside));
        }
      }
    }
  }
}

TEST(PhotometricFactor, FrozenOutsideResidualsReplaceTheBound) {
  const TestScene scene;
  std::mt19937 rng(13);
  auto obs = RandomObservation<8>(rng, scene, 0, 0, Eigen::Isometry3d::Identity(), DsoPattern8());
  std::array<double, 8> frozen;
  for (int m = 0; m < 8; ++m) frozen[m] = 3.0 + m;
  obs.SetOutsideResiduals(frozen);
  const double far[7] = {0, 100, 0, 0, 0, 0, 1};  // far off to the side: outside
  const double* params[1] = {far};
  double r[8];
  Eigen::Matrix<double, 8, 7, Eigen::RowMajor> J;
  double* jac[1] = {J.data()};
  MakeTrackingFactor<8>(obs)->Evaluate(params, r, jac);
  for (int m = 0; m < 8; ++m) EXPECT_EQ(r[m], frozen[m]);
  EXPECT_EQ(J.norm(), 0.0);
}

TEST(PhotometricFactor, MaskedPixelsCountAsOutside) {
  const TestScene scene;
  std::mt19937 rng(11);
  auto obs = RandomObservation<1>(rng, scene, 0, 0, Eigen::Isometry3d::Identity(), SinglePixelPattern());
  const cv::Mat1b all_valid(kHeight, kWidth, uint8_t(255)), none_valid(kHeight, kWidth, uint8_t(0));
  const double x[7] = {0, 0, 0, 0, 0, 0, 1};
  const double* params[1] = {x};
  double r;
  obs.target_mask = &all_valid;
  MakeTrackingFactor<1>(obs)->Evaluate(params, &r, nullptr);
  EXPECT_NE(r, obs.OutsideResidual(0));
  obs.target_mask = &none_valid;
  MakeTrackingFactor<1>(obs)->Evaluate(params, &r, nullptr);
  EXPECT_EQ(r, obs.OutsideResidual(0));
  // One masked pixel among the four the interpolation reads is enough.
  const Eigen::Vector2d uv = obs.host_pixel;  // identity pose, same camera: lands where it started
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      cv::Mat1b one_masked = all_valid.clone();
      one_masked(static_cast<int>(uv.y()) + dy, static_cast<int>(uv.x()) + dx) = 0;
      obs.target_mask = &one_masked;
      MakeTrackingFactor<1>(obs)->Evaluate(params, &r, nullptr);
      EXPECT_EQ(r, obs.OutsideResidual(0)) << dx << " " << dy;
    }
  }
  cv::Mat1b far_masked = all_valid.clone();
  far_masked(static_cast<int>(uv.y()) + 3, static_cast<int>(uv.x())) = 0;
  obs.target_mask = &far_masked;
  MakeTrackingFactor<1>(obs)->Evaluate(params, &r, nullptr);
  EXPECT_NE(r, obs.OutsideResidual(0));
}

}  // namespace
}  // namespace pdlvo
