#include "problems/window_ba.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "common/errors.h"
#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "synthetic/synthesizer.h"
#include "testing/random_pose.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

struct Window {
  Window() {
    synthetic::SynthesisOptions options;
    options.frames = 11;
    options.scale = 0.5;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"),
                                  dir.File("seq"), options);
    reader = std::make_unique<SequenceReader>(dir.File("seq"));
  }
  // Keyframes at frames 0, 2, ..., 10 with ground truth perturbed (the first exact).
  WindowBA Make(double rot_deg, double trans_m, unsigned seed, const WindowBAOptions& options = {}) const {
    WindowBA ba(reader->rig(), options);
    std::mt19937 rng(seed);
    for (int i = 0; i <= 10; i += 2) {
      const Frame f = reader->ReadFrame(i);
      WindowKeyframe k;
      k.id = i;
      Eigen::Isometry3d T = (*reader->ground_truth())[i].T_w_b;
      if (i > 0) {
        T = T * MakeIsometry(SO3ExpQuaternion(rot_deg * M_PI / 180 * testing::RandomVector3(rng, 1.0).normalized()),
                             trans_m * testing::RandomVector3(rng, 1.0).normalized());
      }
      k.T_w_b = PoseToVector(T);
      k.pyramids = BuildPyramids(f.images, {});
      SelectionOptions selection;
      selection.target_total = 1000;
      k.points = SelectPoints(f.images, reader->rig(), ProjectScan(f.scan, reader->rig(), {}), selection);
      ba.AddKeyframe(std::move(k));
    }
    return ba;
  }
  testing::TempDir dir;
  std::unique_ptr<SequenceReader> reader;
};

const Window& TheWindow() {
  static const Window window;
  return window;
}

double Worst(const WindowBA& ba, const SequenceReader& reader, double* worst_rot_deg) {
  double worst = 0.0;
  *worst_rot_deg = 0.0;
  const auto& gt = *reader.ground_truth();
  const Eigen::Isometry3d first = PoseFromArray(ba.keyframes().front().T_w_b.data());
  for (const WindowKeyframe& k : ba.keyframes()) {
    // Relative to the first keyframe, as the gauge defines it.
    const Eigen::Isometry3d est = first.inverse() * PoseFromArray(k.T_w_b.data());
    const Eigen::Isometry3d truth = gt[ba.keyframes().front().id].T_w_b.inverse() * gt[k.id].T_w_b;
    const Eigen::Isometry3d d = truth.inverse() * est;
    worst = std::max(worst, d.translation().norm());
    *worst_rot_deg = std::max(*worst_rot_deg, SO3Log(Eigen::Matrix3d(d.linear())).norm() * 180 / M_PI);
  }
  return worst;
}

TEST(WindowBA, ConvergesFromNoiseAndKeepsTheGauge) {
  const Window& w = TheWindow();
  WindowBA ba = w.Make(1.0, 0.1, 3);
  const auto first_before = ba.keyframes().front().T_w_b;
  double rot_before, rot_after;
  const double before = Worst(ba, *w.reader, &rot_before);
  const WindowBAStats stats = ba.Optimize();
  const double after = Worst(ba, *w.reader, &rot_after);
  std::printf("window BA: worst error %.4f m %.3f deg -> %.4f m %.4f deg, cost %.0f -> %.0f, %d iterations, "
              "%d blocks, build %.1f ms, solve %.1f ms\n",
              before, rot_before, after, rot_after, stats.initial_cost, stats.final_cost, stats.iterations,
              stats.residuals, stats.build_ms, stats.solve_ms);
  EXPECT_LT(after, 0.01);
  EXPECT_LT(rot_after, 0.05);
  EXPECT_EQ(ba.keyframes().front().T_w_b, first_before);  // the gauge: the oldest keyframe did not move
  EXPECT_GT(stats.pair_residuals.size(), 10u);
}

// Keyframes 2 frames (about 0.6 m) apart: the patches around points seen
// ahead grow from one to the next. Warping the pattern by that growth, as the
// default does, ends at least as close to the truth as shifting it unchanged.
TEST(WindowBA, WarpedPatternsEndAsCloseAsUnwarpedOnes) {
  const Window& w = TheWindow();
  double after[2], rot[2];
  const char* warps[2] = {"all", "none"};
  for (int i = 0; i < 2; ++i) {
    WindowBAOptions options;
    options.pattern_warp = warps[i];
    WindowBA ba = w.Make(0.3, 0.03, 5, options);
    ba.Optimize();
    after[i] = Worst(ba, *w.reader, &rot[i]);
    std::printf("pattern_warp %s: worst error %.4f m %.4f deg\n", warps[i], after[i], rot[i]);
  }
  EXPECT_LT(after[0], 0.01);
  EXPECT_LT(rot[0], 0.05);
  EXPECT_LT(after[0], 1.1 * after[1] + 0.001);
  EXPECT_LT(rot[0], 1.1 * rot[1] + 0.005);
}

// One square-root batch per keyframe pair gives Ceres the system of one block
// per observation: the same iterations and the same poses up to rounding.
TEST(WindowBA, SquareRootBatchesSolveLikeOneBlockPerObservation) {
  const Window& w = TheWindow();
  WindowBAOptions per_block;
  per_block.square_root_batch = false;
  per_block.max_levels = 1;
  WindowBAOptions batched = per_block;
  batched.square_root_batch = true;
  WindowBA a = w.Make(0.3, 0.03, 9, batched), b = w.Make(0.3, 0.03, 9, per_block);
  const WindowBAStats sa = a.Optimize(), sb = b.Optimize();
  EXPECT_EQ(sa.iterations, sb.iterations);
  EXPECT_EQ(sa.residuals, sb.residuals);
  EXPECT_NEAR(sa.final_cost, sb.final_cost, 1e-8 * sb.final_cost);
  for (std::size_t i = 0; i < a.keyframes().size(); ++i) {
    const Eigen::Isometry3d d =
        PoseFromArray(a.keyframes()[i].T_w_b.data()).inverse() * PoseFromArray(b.keyframes()[i].T_w_b.data());
    EXPECT_LT(d.translation().norm(), 1e-6) << "keyframe " << i;
    EXPECT_LT(SO3Log(Eigen::Matrix3d(d.linear())).norm(), 1e-7) << "keyframe " << i;
  }
}

// The window BA with automatic derivatives (one block per observation) takes
// the steps of the analytic one: the same selections and poses up to rounding.
TEST(WindowBA, AutomaticDerivativesSolveLikeAnalytic) {
  const Window& w = TheWindow();
  WindowBAOptions analytic;
  analytic.square_root_batch = false;
  analytic.max_levels = 1;
  analytic.iterations_per_level = 5;
  WindowBAOptions automatic = analytic;
  automatic.analytic = false;
  WindowBA a = w.Make(0.3, 0.03, 11, analytic), b = w.Make(0.3, 0.03, 11, automatic);
  const WindowBAStats sa = a.Optimize(), sb = b.Optimize();
  std::printf("window BA analytic: cost %.1f -> %.1f, %d iterations; autodiff: %.1f -> %.1f, %d iterations\n",
              sa.initial_cost, sa.final_cost, sa.iterations, sb.initial_cost, sb.final_cost, sb.iterations);
  EXPECT_EQ(sa.residuals, sb.residuals);
  EXPECT_NEAR(sa.final_cost, sb.final_cost, 1e-6 * sb.final_cost);
  double rot_a, rot_b;
  EXPECT_LT(Worst(a, *w.reader, &rot_a), Worst(w.Make(0.3, 0.03, 11, analytic), *w.reader, &rot_b));
  for (std::size_t i = 0; i < a.keyframes().size(); ++i) {
    const Eigen::Isometry3d d =
        PoseFromArray(a.keyframes()[i].T_w_b.data()).inverse() * PoseFromArray(b.keyframes()[i].T_w_b.data());
    EXPECT_LT(d.translation().norm(), 1e-6) << "keyframe " << i;
    EXPECT_LT(SO3Log(Eigen::Matrix3d(d.linear())).norm(), 1e-7) << "keyframe " << i;
  }
}

// A keyframe that no longer sees what the newest sees leaves first.
TEST(WindowBA, AKeyframeThatLooksAwayLeavesFirst) {
  const Window& w = TheWindow();
  WindowBA ba = w.Make(0.0, 0.0, 1);
  const int n = static_cast<int>(ba.keyframes().size());
  ASSERT_EQ(n, 6);
  // The keyframes 2 frames apart overlap heavily with the newest.
  for (int i = 0; i < n - 1; ++i) EXPECT_GT(ba.OverlapWithNewest(i), 0.3) << "keyframe " << i;
  ASSERT_NE(ba.KeyframeToMarginalize(), ba.keyframes()[2].id);  // so that the case below tests the overlap rule
  // Turn keyframe 2 around (it no longer sees the newest's view): it leaves
  // first, though it is neither the oldest nor the best scored.
  WindowKeyframe* turned = ba.keyframe(ba.keyframes()[2].id);
  const Eigen::Isometry3d T = PoseFromArray(turned->T_w_b.data());
  turned->T_w_b = PoseToVector(T * MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0, 0, M_PI)), Eigen::Vector3d::Zero()));
  EXPECT_LT(ba.OverlapWithNewest(2), 0.05);
  EXPECT_EQ(ba.KeyframeToMarginalize(), ba.keyframes()[2].id);
}

// A window of one camera looking along body z at a wall of points 20 m away,
// keyframes moved sideways to positions `x` (all see what the newest sees).
WindowBA WindowAt(const std::vector<double>& x) {
  Rig rig;
  RigCamera camera;
  camera.intrinsics = PinholeCamera{160, 120, 100.0, 100.0, 79.5, 59.5};
  rig.cameras.push_back(camera);
  WindowBA ba(rig, WindowBAOptions());
  for (std::size_t i = 0; i < x.size(); ++i) {
    WindowKeyframe k;
    k.id = static_cast<int>(i);
    k.T_w_b = PoseToVector(MakeIsometry(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x[i], 0.0, 0.0)));
    k.pyramids = {ImagePyramid(ImageF(120, 160, 100.0f), 1)};
    for (int v = 20; v < 100; v += 10)
      for (int u = 40; u < 120; u += 10) k.points.push_back({0, Eigen::Vector2d(u, v), 20.0, 10.0, DepthSource::kLidarPoint});
    ba.AddKeyframe(std::move(k));
  }
  return ba;
}

// DSO's distance rule keeps the window spread out with its keyframes near the
// newest: of two keyframes at nearly one spot one leaves (the one farther
// from the newest); of evenly spaced ones, one between two neighbours rather
// than the oldest; never one of the newest two.
TEST(WindowBA, TheDistanceRuleKeepsTheWindowSpread) {
  EXPECT_EQ(WindowAt({0, 2, 2.05, 4, 5, 6}).KeyframeToMarginalize(), 1);
  EXPECT_EQ(WindowAt({0, 1, 2, 3, 4, 5}).KeyframeToMarginalize(), 1);
  const int leaving = WindowAt({0, 1, 2, 3, 5.99, 6}).KeyframeToMarginalize();
  EXPECT_LT(leaving, 4);
  for (int i = 0; i < 6; ++i) EXPECT_GT(WindowAt({0, 1, 2, 3, 4, 5}).OverlapWithNewest(i), 0.5);
}

// Gauss-Newton step of H dx = -g with the oldest keyframe (the gauge) fixed.
Eigen::VectorXd Step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g) {
  const int n = static_cast<int>(g.size()) - 6;
  return -H.bottomRightCorner(n, n).ldlt().solve(g.tail(n));
}

TEST(WindowBA, MarginalizationPriorIsExact) {
  const Window& w = TheWindow();
  WindowBA ba = w.Make(0.3, 0.03, 5);
  ba.Optimize();
  // Move away from the optimum a little so the gradient is not ~0.
  for (int i = 1; i < static_cast<int>(ba.keyframes().size()); ++i) {
    WindowKeyframe* k = ba.keyframe(ba.keyframes()[i].id);
    k->T_w_b.head<3>() += Eigen::Vector3d(0.004, -0.003, 0.002) * i;
  }
  Eigen::MatrixXd H_full, H_after;
  Eigen::VectorXd g_full, g_after;
  ba.Linearize(&H_full, &g_full);
  const int m = 2;  // the third keyframe of six
  ba.Marginalize(ba.keyframes()[m].id);
  ASSERT_NE(ba.prior(), nullptr);
  EXPECT_EQ(ba.keyframes().size(), 5u);
  ba.Linearize(&H_after, &g_after);
  // The full step, restricted to the kept keyframes, equals the step of the
  // remaining residuals plus the prior.
  const Eigen::VectorXd full = Step(H_full, g_full);
  Eigen::VectorXd full_kept(full.size() - 6);
  full_kept << full.head(6 * (m - 1)), full.tail(full.size() - 6 * m);
  const Eigen::VectorXd after = Step(H_after, g_after);
  EXPECT_LT((after - full_kept).norm(), 1e-6 * full_kept.norm()) << "full " << full_kept.transpose() << "\nafter "
                                                                  << after.transpose();
  // Again, now folding the first prior into the second.
  const Eigen::VectorXd step_with_prior = Step(H_after, g_after);
  const int m2 = 1;
  ba.Marginalize(ba.keyframes()[m2].id);
  Eigen::MatrixXd H_second;
  Eigen::VectorXd g_second;
  ba.Linearize(&H_second, &g_second);
  Eigen::VectorXd expected(step_with_prior.size() - 6);
  expected << step_with_prior.head(6 * (m2 - 1)), step_with_prior.tail(step_with_prior.size() - 6 * m2);
  EXPECT_LT((Step(H_second, g_second) - expected).norm(), 1e-6 * expected.norm());
}

// The prior's residuals at the window's current poses.
Eigen::VectorXd PriorResiduals(WindowBA& ba) {
  const MarginalizationPrior& prior = *ba.prior();
  std::vector<const double*> blocks;
  for (int id : prior.keyframe_ids()) blocks.push_back(ba.keyframe(id)->T_w_b.data());
  Eigen::VectorXd r(prior.rank());
  EXPECT_TRUE(prior.Evaluate(blocks.data(), r.data(), nullptr));
  return r;
}

// Every pose of the window as G T_w_b.
void MoveWorld(WindowBA& ba, const Eigen::Isometry3d& G) {
  for (const WindowKeyframe& k : std::vector<WindowKeyframe>(ba.keyframes()))
    ba.keyframe(k.id)->T_w_b = PoseToVector(G * PoseFromArray(k.T_w_b.data()));
}

// Each keyframe of `from` moved its own way from where it is there: about
// `move_m` metres and 0.1 * move_m radians.
void MoveApart(const std::vector<WindowKeyframe>& from, double move_m, unsigned seed, WindowBA* ba) {
  std::mt19937 rng(seed);
  for (const WindowKeyframe& k : from) {
    Vector6d xi;
    xi << move_m * testing::RandomVector3(rng, 1.0), 0.1 * move_m * testing::RandomVector3(rng, 1.0);
    ba->keyframe(k.id)->T_w_b = PoseToVector(PoseFromArray(k.T_w_b.data()) * SE3Exp(xi));
  }
}

// The prior's largest curvature along the gauge (the photometric residuals do
// not change when the whole window moves by G = Exp(e d)), relative to its
// largest curvature in any direction: |dr/de|^2 / sigma_max(J0)^2 over the six
// unit directions d. Numeric, central differences.
double GaugeCurvature(WindowBA& ba) {
  const double sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(ba.prior()->J0()).singularValues()(0);
  const double e = 1e-6;
  double largest = 0.0;
  for (int i = 0; i < 6; ++i) {
    Vector6d d = Vector6d::Zero();
    d(i) = e;
    MoveWorld(ba, SE3Exp(d));
    const Eigen::VectorXd plus = PriorResiduals(ba);
    MoveWorld(ba, SE3Exp(-2.0 * d));
    const Eigen::VectorXd minus = PriorResiduals(ba);
    MoveWorld(ba, SE3Exp(d));
    largest = std::max(largest, ((plus - minus) / (2.0 * e)).squaredNorm() / (sigma * sigma));
  }
  return largest;
}

// First-estimate Jacobians (docs/design.md 4.4): the prior is linearised at x0
// and keeps the gauge as its null space there, while the residuals of the
// keyframes it ties are linearised wherever the BA has moved them. The window
// holds its oldest keyframe constant, so the gauge never moves; what the
// mismatch costs is the prior's information along the residuals' gauge
// directions once the keyframes have moved. Measured here, for moves from x0
// of the size the window makes (millimetres to centimetres).
TEST(WindowBA, ThePriorStaysBlindToTheGaugeAsTheKeyframesMove) {
  const Window& w = TheWindow();
  WindowBA ba = w.Make(0.3, 0.03, 5);
  ba.Optimize();
  ba.Marginalize(ba.keyframes()[2].id);
  ASSERT_NE(ba.prior(), nullptr);
  const std::vector<WindowKeyframe> at_x0 = ba.keyframes();
  // At x0, and after any move of the whole window (exactly: Log(x0^-1 G x0)
  // = Ad(x0^-1) log G lies in the prior's null space).
  EXPECT_LT(GaugeCurvature(ba), 1e-9);
  const Eigen::VectorXd r_x0 = PriorResiduals(ba);
  MoveWorld(ba, MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.0, 0.0, 0.5)), Eigen::Vector3d(3.0, -2.0, 0.5)));
  EXPECT_LT((PriorResiduals(ba) - r_x0).norm(), 1e-6 * r_x0.norm());
  EXPECT_LT(GaugeCurvature(ba), 1e-9);
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(ba.prior()->J0()).singularValues();
  const double weakest = std::pow(sigma(sigma.size() - 1) / sigma(0), 2);
  std::printf("the prior's weakest direction holds %.3g of its largest curvature\n", weakest);
  // Keyframes moved apart, each its own way (rotation, translation).
  std::vector<double> curvature;
  for (double move : {0.001, 0.01, 0.1}) {
    MoveApart(at_x0, move, 11, &ba);
    curvature.push_back(GaugeCurvature(ba));
    std::printf("keyframes moved %.3f m, %.3f rad from x0: gauge curvature of the prior %.3g of its largest\n", move,
                0.1 * move, curvature.back());
  }
  // It grows with the square of the move; at the window's scale (1 cm) it
  // stays two orders below the weakest information the prior holds, at 10 cm
  // it would reach it.
  EXPECT_GT(curvature[1], 10.0 * curvature[0]);
  EXPECT_GT(curvature[2], 10.0 * curvature[1]);
  EXPECT_LT(curvature[1], 0.01 * weakest);
}

// The curvature of the window's whole system (Linearize: residuals and
// prior) along moving every keyframe as one from x0 (the prior's
// linearisation points, delta_k = Ad(T_k0^-1) xi), relative to its largest,
// after the keyframes moved apart from x0 by about `move` metres.
double GaugeCurvatureOfTheSystemAtX0(const WindowBAOptions& options, double move) {
  WindowBA ba = TheWindow().Make(0.3, 0.03, 5, options);
  ba.Optimize();
  ba.Marginalize(ba.keyframes()[2].id);
  const std::vector<WindowKeyframe> at_x0 = ba.keyframes();
  EXPECT_EQ(ba.prior()->keyframe_ids().size(), at_x0.size());  // the prior ties every keyframe left
  MoveApart(at_x0, move, 11, &ba);
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  ba.Linearize(&H, &g);
  const int n = static_cast<int>(at_x0.size());
  Eigen::MatrixXd gauge(6 * n, 6);
  for (int k = 0; k < n; ++k)
    gauge.middleRows<6>(6 * k) = SE3Adjoint(PoseFromArray(at_x0[k].T_w_b.data()).inverse());
  const double largest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().maxCoeff();
  double curvature = 0.0;
  for (int i = 0; i < 6; ++i) {
    const Eigen::VectorXd v = gauge.col(i).normalized();
    curvature = std::max(curvature, v.dot(H * v) / largest);
  }
  return curvature;
}

// First-estimate Jacobians give the residuals of the keyframes the prior ties
// the prior's gauge: moved apart from x0, the system stays blind to moving the
// window as one from x0. Without them the residuals' gauge follows the
// estimate and the prior's stays at x0, and between them the system holds
// information on a direction nothing observes.
TEST(WindowBA, FirstEstimateJacobiansKeepOneGaugeForResidualsAndPrior) {
  WindowBAOptions first_estimates;
  first_estimates.first_estimate_jacobians = true;
  const double with = GaugeCurvatureOfTheSystemAtX0(first_estimates, 0.01);
  const double without = GaugeCurvatureOfTheSystemAtX0(WindowBAOptions(), 0.01);
  std::printf("keyframes 1 cm from x0: curvature of the system along x0's gauge %.3g of its largest with "
              "first-estimate Jacobians, %.3g without\n",
              with, without);
  EXPECT_LT(with, 1e-9);
  EXPECT_GT(without, 1000.0 * with);
}

// Marginalising a keyframe leaves the window's system, at the current
// estimate, the Schur complement of what it was: the prior replaces the
// residuals that touched the keyframe and the old prior. With first-estimate
// Jacobians the new prior is expanded at the kept keyframes' first estimates,
// not where they are now, and this must still hold: the same curvature, and
// the same gradient at the current estimate.
TEST(WindowBA, MarginalisingWithFirstEstimatesLeavesTheSchurComplement) {
  WindowBAOptions options;
  options.first_estimate_jacobians = true;
  WindowBA ba = TheWindow().Make(0.3, 0.03, 5, options);
  ba.Optimize();
  ba.Marginalize(ba.keyframes()[1].id);
  // Move the kept keyframes off their first estimates, as the BA would.
  MoveApart(std::vector<WindowKeyframe>(ba.keyframes()), 0.01, 3, &ba);
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  ba.Linearize(&H, &g);
  // The Schur complement on the tangent rows of the kept keyframes (r) and
  // the leaving one (m), taken with Eigen's indexed views.
  const int leaving = 1;
  std::vector<int> r, m;
  for (int row = 0; row < H.rows(); ++row) (row / 6 == leaving ? m : r).push_back(row);
  const Eigen::MatrixXd Hmm_inv = H(m, m).inverse();
  const Eigen::MatrixXd H_star = H(r, r) - H(r, m) * Hmm_inv * H(m, r);
  const Eigen::VectorXd g_star = g(r) - H(r, m) * Hmm_inv * g(m);

  ba.Marginalize(ba.keyframes()[leaving].id);
  Eigen::MatrixXd H_after;
  Eigen::VectorXd g_after;
  ba.Linearize(&H_after, &g_after);
  EXPECT_LT((H_after - H_star).norm(), 1e-6 * H_star.norm());
  EXPECT_LT((g_after - g_star).norm(), 1e-4 * g_star.norm()) << g_after.norm() << " vs " << g_star.norm();
  // At least one kept keyframe is expanded away from where it is now.
  const MarginalizationPrior& prior = *ba.prior();
  bool away = false;
  for (std::size_t i = 0; i < prior.keyframe_ids().size(); ++i)
    away |= !prior.linearization_points()[i].isApprox(ba.keyframe(prior.keyframe_ids()[i])->T_w_b);
  EXPECT_TRUE(away);
}

TEST(WindowBA, FirstEstimateJacobiansNeedAnalyticDerivatives) {
  WindowBAOptions options;
  options.first_estimate_jacobians = true;
  options.analytic = false;
  EXPECT_THROW(WindowBA(TheWindow().reader->rig(), options), InputError);
}

}  // namespace
}  // namespace pdlvo
