#include "problems/window_ba.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/errors.h"
#include "factors/loss_factory.h"
#include "factors/photometric_factor.h"
#include "factors/square_root_batch.h"
#include "geometry/pose_manifold.h"
#include "image/image_sampler.h"

namespace pdlvo {
namespace {

constexpr int kN = 8;

BlockForm FormOf(const WindowBAOptions& options) {
  if (!options.analytic) return BlockForm::kAutomatic;
  return options.square_root_batch ? BlockForm::kSquareRootBatch : BlockForm::kAnalytic;
}

}  // namespace

WindowBA::WindowBA(const Rig& rig, const WindowBAOptions& options)
    : rig_(rig), options_(options), form_(FormOf(options)), masks_(RigMaskPyramids(rig, options.max_levels)) {
  selection_.loss_scale = options.loss_scale;
  selection_.outlier_rms = options.outlier_rms;
  selection_.saturation = options.saturation;
  selection_.brightness = ParseBrightnessMode(options.brightness);
  CHECK(options.pattern_warp == "none" || options.pattern_warp == "all")
      << "ba pattern_warp must be none or all, not " << options.pattern_warp;
  if (options.first_estimate_jacobians && !options.analytic)
    throw InputError("first-estimate Jacobians need analytic derivatives (ba.analytic: true)");
}

std::vector<const double*> WindowBA::FirstEstimates() const {
  if (!options_.first_estimate_jacobians) return {};
  std::vector<const double*> first(keyframes_.size(), nullptr);
  if (prior_ == nullptr) return first;
  for (std::size_t i = 0; i < prior_->keyframe_ids().size(); ++i)
    for (std::size_t k = 0; k < keyframes_.size(); ++k)
      if (keyframes_[k].id == prior_->keyframe_ids()[i]) first[k] = prior_->linearization_points()[i].data();
  return first;
}

void WindowBA::AddKeyframe(WindowKeyframe keyframe) {
  CHECK_EQ(static_cast<int>(keyframe.pyramids.size()), rig_.num_cameras());
  for (const WindowKeyframe& k : keyframes_) CHECK_NE(k.id, keyframe.id) << "keyframe ids must be unique";
  keyframes_.push_back(std::move(keyframe));
}

WindowKeyframe* WindowBA::keyframe(int id) {
  for (WindowKeyframe& k : keyframes_)
    if (k.id == id) return &k;
  return nullptr;
}

std::vector<std::vector<CameraView>> WindowBA::ViewsAt(int level) const {
  std::vector<int> all(rig_.num_cameras());
  for (int c = 0; c < rig_.num_cameras(); ++c) all[c] = c;
  std::vector<std::vector<CameraView>> views;
  views.reserve(keyframes_.size());
  for (const WindowKeyframe& k : keyframes_)
    views.push_back(MakeViews(rig_, k.pyramids, masks_, CaptureExtrinsics(rig_, k.twist), all, level));
  return views;
}

std::vector<PhotometricBlock<kN>> WindowBA::Select(const std::vector<std::vector<CameraView>>& views, int level,
                                                   int touching, bool estimate_brightness,
                                                   BrightnessMap* brightness_map) const {
  const int n = static_cast<int>(keyframes_.size());
  const int cameras = rig_.num_cameras();
  std::vector<Eigen::Isometry3d> T_w_b;
  T_w_b.reserve(n);
  for (const WindowKeyframe& k : keyframes_) T_w_b.push_back(PoseFromArray(k.T_w_b.data()));
  // Brightness of (host s, target l, camera j) at index (s n + l) cameras + j.
  const auto pair_index = [&](int s, int l, int j) { return (s * n + l) * cameras + j; };
  std::vector<Brightness> brightness(n * n * cameras);
  for (int s = 0; s < n; ++s)
    for (int l = 0; l < n; ++l)
      for (int j = 0; j < cameras; ++j) {
        const auto it = brightness_map->find({keyframes_[s].id, keyframes_[l].id, j});
        if (it != brightness_map->end()) brightness[pair_index(s, l, j)] = it->second;
      }
  // Blocks are large: reserve for every point in every other keyframe, so
  // that growing the vector never copies them.
  std::size_t most = 0;
  for (const WindowKeyframe& k : keyframes_) most += k.points.size() * (n - 1);
  std::vector<PhotometricBlock<kN>> blocks;
  blocks.reserve(most);
  const bool warp = options_.pattern_warp == "all";
  // Camera j of keyframe l <- body of keyframe s, at pair_index(s, l, j).
  std::vector<Eigen::Isometry3d> T_cam_host(n * n * cameras);
  for (int s = 0; s < n; ++s)
    for (int l = 0; l < n; ++l) {
      const Eigen::Isometry3d T_l_s = T_w_b[l].inverse() * T_w_b[s];
      for (int j = 0; j < cameras; ++j) T_cam_host[pair_index(s, l, j)] = views[l][j].T_cam_body * T_l_s;
    }
  for (int s = 0; s < n; ++s) {
    for (int i = 0; i < static_cast<int>(keyframes_[s].points.size()); ++i) {
      const DepthPoint& dp = keyframes_[s].points[i];
      const int j = dp.camera;
      if (!views[s][j].available) continue;
      HostSample<kN> host;
      if (!SampleHost(views[s][j], j, dp.pixel, DepthAtLevel(dp, level), level, options_.gradient_weight, &host))
        continue;
      for (int l = 0; l < n; ++l) {
        if (l == s || !views[l][j].available) continue;
        if (touching >= 0 && s != touching && l != touching) continue;
        AddCandidate(host, views[s][j], views[l][j], T_cam_host[pair_index(s, l, j)], warp, options_.saturation, s, l,
                     pair_index(s, l, j), i, &blocks);
      }
    }
  }
  // Coarse levels start far from the solution: their outlier threshold adapts
  // to the typical residual. The finest level uses the fixed threshold, so
  // that a block's selection does not depend on the others (marginalisation
  // linearises exactly the blocks the solve used).
  BlockSelectionOptions selection = selection_;
  selection.adaptive_outliers = level > 0;
  FinishSelection(selection, estimate_brightness, &blocks, &brightness);
  if (estimate_brightness) {
    for (int s = 0; s < n; ++s)
      for (int l = 0; l < n; ++l)
        for (int j = 0; j < cameras; ++j)
          if (s != l) (*brightness_map)[{keyframes_[s].id, keyframes_[l].id, j}] = brightness[pair_index(s, l, j)];
  }
  return blocks;
}

WindowBAStats WindowBA::Optimize() {
  WindowBAStats stats;
  if (keyframes_.size() < 2) return stats;
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options_.loss, options_.loss_scale, kN);
  PoseManifold manifold;
  int levels = options_.max_levels;
  for (const WindowKeyframe& k : keyframes_)
    for (const ImagePyramid& p : k.pyramids)
      if (p.num_levels() > 0) levels = std::min(levels, p.num_levels());
  bool first = true;
  for (int level = levels - 1; level >= 0; --level) {
    const std::vector<std::vector<CameraView>> views = ViewsAt(level);
    for (int pass = 0; pass < options_.reselections; ++pass) {
      const auto build_start = std::chrono::steady_clock::now();
      const std::vector<PhotometricBlock<kN>> blocks = Select(views, level, -1, true, &brightness_);
      ceres::Problem::Options problem_options;
      problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.disable_all_safety_checks = true;
      ceres::Problem problem(problem_options);
      std::vector<double*> poses;
      for (WindowKeyframe& k : keyframes_) {
        problem.AddParameterBlock(k.T_w_b.data(), 7, &manifold);
        poses.push_back(k.T_w_b.data());
      }
      problem.SetParameterBlockConstant(keyframes_.front().T_w_b.data());  // the gauge
      std::vector<std::unique_ptr<ceres::CostFunction>> factors;
      AddBlocks(blocks, form_, loss.get(), poses, &problem, &factors, FirstEstimates());
      if (prior_ != nullptr && prior_->rank() > 0) {
        std::vector<double*> blocks_of_prior;
        for (int id : prior_->keyframe_ids()) {
          WindowKeyframe* k = keyframe(id);
          CHECK(k != nullptr) << "the prior names keyframe " << id << ", which is not in the window";
          blocks_of_prior.push_back(k->T_w_b.data());
        }
        problem.AddResidualBlock(prior_.get(), nullptr, blocks_of_prior);
      }
      stats.build_ms += ElapsedMs(build_start);
      const auto solve_start = std::chrono::steady_clock::now();
      ceres::Solver::Options solver_options;
      // Each row touches two 6-DoF blocks: the sparse normal equations are
      // formed far faster than the dense ones of the whole 6n window.
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.max_num_iterations = options_.iterations_per_level;
      solver_options.num_threads = options_.num_threads;
      solver_options.logging_type = ceres::SILENT;
      solver_options.function_tolerance = 1e-6;
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &problem, &summary);
      stats.solve_ms += ElapsedMs(solve_start);
      if (first) stats.initial_cost = summary.initial_cost;
      first = false;
      stats.final_cost = summary.final_cost;
      stats.iterations += static_cast<int>(summary.iterations.size()) - 1;
      stats.residuals = static_cast<int>(blocks.size());
      if (level == 0) {
        stats.pair_residuals.clear();
        for (const PhotometricBlock<kN>& b : blocks)
          ++stats.pair_residuals[{keyframes_[b.host_pose].id, keyframes_[b.target_pose].id}];
      }
    }
  }
  return stats;
}

void WindowBA::Linearize(int touching, Eigen::MatrixXd* H, Eigen::VectorXd* g) const {
  const int n = static_cast<int>(keyframes_.size());
  H->setZero(6 * n, 6 * n);
  g->setZero(6 * n);
  BrightnessMap brightness = brightness_;
  const std::vector<std::vector<CameraView>> views = ViewsAt(0);  // the blocks point into them
  const std::vector<PhotometricBlock<kN>> blocks = Select(views, 0, touching, false, &brightness);
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options_.loss, options_.loss_scale, kN);
  const std::vector<const double*> first_estimates = FirstEstimates();
  for (const PhotometricBlock<kN>& b : blocks) {
    const std::array<const double*, 2> first =
        first_estimates.empty()
            ? std::array<const double*, 2>{nullptr, nullptr}
            : std::array<const double*, 2>{first_estimates[b.host_pose], first_estimates[b.target_pose]};
    const PhotometricBAFactor<kN> factor(b.obs, first);
    const double* params[2] = {keyframes_[b.host_pose].T_w_b.data(), keyframes_[b.target_pose].T_w_b.data()};
    Eigen::Matrix<double, kN, 1> r;
    Eigen::Matrix<double, kN, 7, Eigen::RowMajor> Ja[2];
    double* jac[2] = {Ja[0].data(), Ja[1].data()};
    factor.Evaluate(params, r.data(), jac);
    // Robust weight of the block (iteratively reweighted least squares).
    double rho[3];
    loss->Evaluate(r.squaredNorm(), rho);
    const double w = rho[1];
    const int idx[2] = {b.host_pose, b.target_pose};
    Eigen::Matrix<double, kN, 6> J[2];
    for (int i = 0; i < 2; ++i) J[i] = Ja[i] * PoseManifold::PlusJacobianAt(params[i]);
    for (int i = 0; i < 2; ++i) {
      g->segment<6>(6 * idx[i]) += w * J[i].transpose() * r;
      for (int k = 0; k < 2; ++k) H->block<6, 6>(6 * idx[i], 6 * idx[k]) += w * J[i].transpose() * J[k];
    }
  }
  if (prior_ != nullptr && prior_->rank() > 0) {
    const int m = prior_->rank();
    std::vector<const double*> params;
    std::vector<int> idx;
    for (int id : prior_->keyframe_ids()) {
      for (int k = 0; k < n; ++k) {
        if (keyframes_[k].id == id) {
          params.push_back(keyframes_[k].T_w_b.data());
          idx.push_back(k);
        }
      }
    }
    CHECK_EQ(params.size(), prior_->keyframe_ids().size());
    const int blocks_of_prior = static_cast<int>(params.size());
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> Ja(blocks_of_prior, Eigen::MatrixXd(m, 7));
    std::vector<double*> jac;
    jac.reserve(Ja.size());
    for (auto& J : Ja) jac.push_back(J.data());
    Eigen::VectorXd r(m);
    prior_->Evaluate(params.data(), r.data(), jac.data());
    for (int i = 0; i < blocks_of_prior; ++i) {
      const Eigen::MatrixXd Ji = Ja[i] * PoseManifold::PlusJacobianAt(params[i]);
      g->segment<6>(6 * idx[i]) += Ji.transpose() * r;
      for (int k = 0; k < blocks_of_prior; ++k) {
        const Eigen::MatrixXd Jk = Ja[k] * PoseManifold::PlusJacobianAt(params[k]);
        H->block<6, 6>(6 * idx[i], 6 * idx[k]) += Ji.transpose() * Jk;
      }
    }
  }
}

double WindowBA::OverlapWithNewest(int index) const {
  const WindowKeyframe& k = keyframes_[index];
  const WindowKeyframe& newest = keyframes_.back();
  if (k.points.empty()) return 0.0;
  const Eigen::Isometry3d T_newest_k = PoseFromArray(newest.T_w_b.data()).inverse() * PoseFromArray(k.T_w_b.data());
  int visible = 0;
  for (const DepthPoint& dp : k.points) {
    const RigCamera& cam = rig_.cameras[dp.camera];
    if (newest.pyramids[dp.camera].num_levels() == 0) continue;
    const Eigen::Vector3d p_c =
        cam.T_cam_body * (T_newest_k * (cam.T_cam_body.inverse() * cam.intrinsics.Unproject(dp.pixel, dp.depth)));
    visible += p_c.z() >= kMinDepth && cam.intrinsics.IsInside(cam.intrinsics.Project(p_c), kPatternRadius);
  }
  return static_cast<double>(visible) / k.points.size();
}

int WindowBA::KeyframeToMarginalize() const {
  const int n = static_cast<int>(keyframes_.size());
  CHECK_GE(n, 3) << "the newest two keyframes always stay: nothing to choose from";
  for (int i = 0; i < n - 2; ++i)
    if (OverlapWithNewest(i) < options_.marginalize_min_overlap) return keyframes_[i].id;
  constexpr double kEpsilonM = 0.01;  // keeps 1 / d finite for keyframes at one spot
  std::vector<Eigen::Vector3d> position;
  for (const WindowKeyframe& k : keyframes_) position.emplace_back(PoseFromArray(k.T_w_b.data()).translation());
  int best = 0;
  double best_score = -1.0;
  for (int i = 0; i < n - 2; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n - 2; ++j)
      if (j != i) sum += 1.0 / ((position[i] - position[j]).norm() + kEpsilonM);
    const double score = std::sqrt((position[i] - position[n - 1]).norm()) * sum;
    if (score > best_score) {
      best_score = score;
      best = i;
    }
  }
  return keyframes_[best].id;
}

double WindowBA::Marginalize(int id) {
  const auto start = std::chrono::steady_clock::now();
  int m = -1;
  for (int k = 0; k < static_cast<int>(keyframes_.size()); ++k)
    if (keyframes_[k].id == id) m = k;
  CHECK_GE(m, 0) << "keyframe " << id << " is not in the window";
  // Every residual touching m, and the old prior (which the new one replaces).
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Linearize(m, &H, &g);
  const int n = static_cast<int>(keyframes_.size());
  // Reorder: kept keyframes first, then m.
  std::vector<int> kept;
  for (int k = 0; k < n; ++k)
    if (k != m) kept.push_back(k);
  const int r = 6 * static_cast<int>(kept.size());
  Eigen::MatrixXd Hrr(r, r), Hrm(r, 6);
  Eigen::VectorXd gr(r);
  for (int a = 0; a < static_cast<int>(kept.size()); ++a) {
    gr.segment<6>(6 * a) = g.segment<6>(6 * kept[a]);
    Hrm.block<6, 6>(6 * a, 0) = H.block<6, 6>(6 * kept[a], 6 * m);
    for (int b = 0; b < static_cast<int>(kept.size()); ++b)
      Hrr.block<6, 6>(6 * a, 6 * b) = H.block<6, 6>(6 * kept[a], 6 * kept[b]);
  }
  const Eigen::Matrix<double, 6, 6> Hmm = H.block<6, 6>(6 * m, 6 * m);
  const Vector6d gm = g.segment<6>(6 * m);
  // H_mm^-1 through its eigen-decomposition (pseudo-inverse where unobserved).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(Hmm);
  Eigen::Matrix<double, 6, 1> inv = Eigen::Matrix<double, 6, 1>::Zero();
  const double largest = std::max(eigen.eigenvalues().maxCoeff(), 0.0);
  for (int i = 0; i < 6; ++i)
    if (eigen.eigenvalues()[i] > options_.relative_eigenvalue_threshold * largest) inv[i] = 1.0 / eigen.eigenvalues()[i];
  const Eigen::Matrix<double, 6, 6> Hmm_inv = eigen.eigenvectors() * inv.asDiagonal() * eigen.eigenvectors().transpose();
  const Eigen::MatrixXd H_star = Hrr - Hrm * Hmm_inv * Hrm.transpose();
  Eigen::VectorXd g_star = gr - Hrm * Hmm_inv * gm;
  std::vector<int> ids;
  std::vector<MarginalizationPrior::Pose> x0;
  const std::vector<const double*> first_estimates = FirstEstimates();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(r);  // current estimate (-) x0, per kept keyframe
  for (int a = 0; a < static_cast<int>(kept.size()); ++a) {
    const int k = kept[a];
    ids.push_back(keyframes_[k].id);
    // A keyframe the old prior tied keeps its first estimate; the others
    // start theirs here.
    if (first_estimates.empty() || first_estimates[k] == nullptr) {
      x0.push_back(keyframes_[k].T_w_b);
      continue;
    }
    x0.push_back(Eigen::Map<const MarginalizationPrior::Pose>(first_estimates[k]));
    MarginalizationPrior::Pose x = keyframes_[k].T_w_b;
    if (x.tail<4>().dot(x0.back().tail<4>()) < 0.0) x.tail<4>() *= -1.0;
    PoseManifold().Minus(x.data(), x0.back().data(), d.data() + 6 * a);
  }
  // H and g are the model at the current estimate; expanded at x0 instead
  // (with the constant Jacobian J0), the gradient there is g - H d.
  g_star -= H_star * d;
  prior_ = MarginalizationPrior::FromInformation(H_star, g_star, ids, x0, options_.relative_eigenvalue_threshold,
                                                 options_.first_estimate_jacobians);
  keyframes_.erase(keyframes_.begin() + m);
  for (auto it = brightness_.begin(); it != brightness_.end();) {
    const auto& [host, target, camera] = it->first;
    (void)camera;
    it = (host == id || target == id) ? brightness_.erase(it) : std::next(it);
  }
  return ElapsedMs(start);
}

}  // namespace pdlvo
