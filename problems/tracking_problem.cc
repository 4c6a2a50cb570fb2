#include "problems/tracking_problem.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/image_sampler.h"
#include "core/pose_manifold.h"
#include "factors/loss_factory.h"
#include "factors/photometric_factor.h"
#include "factors/square_root_batch.h"

namespace pdlvo {
namespace {

// Pattern pixels must stay this far inside the images for interpolation.
constexpr double kPatternRadius = 2.0;

double Millis(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

template <int N>
Pattern<N> PatternOf();
template <>
Pattern<8> PatternOf<8>() {
  return DsoPattern8();
}
template <>
Pattern<1> PatternOf<1>() {
  return SinglePixelPattern();
}

}  // namespace

Tracker::Tracker(const Rig& rig, const TrackingOptions& options) : rig_(rig), options_(options) {
  CHECK(options.pattern_size == 8 || options.pattern_size == 1) << "pattern_size must be 8 or 1";
  CHECK(options.pattern_warp == "none" || options.pattern_warp == "cross_view" || options.pattern_warp == "all")
      << "pattern_warp must be none, cross_view or all, not " << options.pattern_warp;
  cameras_ = options.cameras;
  if (cameras_.empty()) {
    for (int c = 0; c < rig.num_cameras(); ++c) cameras_.push_back(c);
  }
  for (int c : cameras_) CHECK(c >= 0 && c < rig.num_cameras()) << "camera " << c << " is not in the rig";
  const int n = rig.num_cameras();
  brightness_.assign(n, std::vector<Brightness>(n));
}

void Tracker::SetKeyframe(const std::vector<ImagePyramid>& pyramids, const std::vector<DepthPoint>& points) {
  CHECK_EQ(static_cast<int>(pyramids.size()), rig_.num_cameras());
  levels_ = options_.max_levels;
  for (const ImagePyramid& p : pyramids) {
    if (p.num_levels() > 0) levels_ = std::min(levels_, p.num_levels());
  }
  points_.clear();
  const bool eight = options_.pattern_size == 8;
  const auto pattern8 = DsoPattern8();
  for (const DepthPoint& dp : points) {
    if (std::find(cameras_.begin(), cameras_.end(), dp.camera) == cameras_.end()) continue;
    const ImagePyramid& pyramid = pyramids[dp.camera];
    if (pyramid.num_levels() == 0) continue;
    const RigCamera& cam = rig_.cameras[dp.camera];
    HostPoint hp;
    hp.camera = dp.camera;
    hp.pixel = dp.pixel;
    hp.depth = dp.depth;
    hp.p_bk = cam.T_cam_body.inverse() * cam.intrinsics.Unproject(dp.pixel, dp.depth);
    hp.intensities.resize(levels_);
    hp.valid.assign(levels_, false);
    for (int k = 0; k < levels_; ++k) {
      const ImageSampler sampler(pyramid.level(k));
      const Eigen::Vector2d uk = PinholeCamera::ToLevel(dp.pixel, k);
      bool valid = true;
      for (int m = 0; m < (eight ? 8 : 1) && valid; ++m) {
        const Eigen::Vector2d q = uk + (eight ? pattern8[m] : Eigen::Vector2i::Zero()).cast<double>();
        valid = sampler.InBounds(q.x(), q.y());
        if (valid) hp.intensities[k][m] = sampler(q.x(), q.y());
      }
      hp.valid[k] = valid;
    }
    points_.push_back(std::move(hp));
  }
}

template <int N>
TrackingResult Tracker::TrackImpl(const std::vector<ImagePyramid>& current, const Eigen::Isometry3d& initial) const {
  CHECK_EQ(static_cast<int>(current.size()), rig_.num_cameras());
  const auto start = std::chrono::steady_clock::now();
  const int n = rig_.num_cameras();
  const auto pattern = PatternOf<N>();
  TrackingResult result;
  result.brightness = brightness_;
  Eigen::Matrix<double, 7, 1> x = PoseToVector(initial);
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options_.loss, options_.loss_scale, N);
  PoseManifold manifold;  // not owned by the problems below
  int levels = levels_;
  for (int c : cameras_) {
    if (current[c].num_levels() > 0) levels = std::min(levels, current[c].num_levels());
  }

  const bool warp_all = options_.pattern_warp == "all";
  const bool warp_cross_view = options_.pattern_warp == "cross_view";
  for (int level = levels - 1; level >= 0; --level) {
    const auto level_start = std::chrono::steady_clock::now();
    TrackingLevelStats stats;
    stats.level = level;
    // Per camera at this level: intrinsics (host and target), and the
    // sampler of the current image where there is one.
    std::vector<ImageSampler> samplers(n);
    std::vector<PinholeCamera> intrinsics(n);
    std::vector<bool> available(n, false);
    for (int c : cameras_) {
      intrinsics[c] = rig_.cameras[c].intrinsics.AtLevel(level);
      if (current[c].num_levels() <= level) continue;
      samplers[c] = ImageSampler(current[c].level(level));
      available[c] = true;
    }
    // What every block of a (keyframe camera j, current camera l) pair shares
    // at this level: a block starts as a copy of it.
    std::vector<PhotometricObservation<N>> pair_blocks(n * n);
    for (int j : cameras_) {
      for (int l : cameras_) {
        if (!available[l]) continue;
        PhotometricObservation<N>& obs = pair_blocks[j * n + l];
        obs.host_camera = rig_.cameras[j].intrinsics;
        obs.T_hostcam_body = rig_.cameras[j].T_cam_body;
        obs.T_targetcam_body = rig_.cameras[l].T_cam_body;
        obs.target_camera = intrinsics[l];
        obs.target_image = &samplers[l];
        obs.offsets = pattern;
      }
    }
    const int passes = level < options_.single_selection_below ? 1 : options_.reselections;
    for (int pass = 0; pass < passes; ++pass) {
      auto phase_start = std::chrono::steady_clock::now();
      // Adds the time since the last call to *ms.
      const auto lap = [&phase_start](double* ms) {
        *ms += Millis(phase_start);
        phase_start = std::chrono::steady_clock::now();
      };
      const Eigen::Isometry3d T = PoseFromArray(x.data());
      // Select the pairs at the current estimate.
      const int stride = std::min(1 << level, std::max(1, options_.max_coarse_stride));
      std::vector<PhotometricObservation<N>> blocks;
      blocks.reserve(2 * (points_.size() / stride + 1));
      std::vector<const HostPoint*> hosts;  // per block
      std::vector<int> targets;            // per block
      std::vector<double> block_rms;       // per block, at the current estimate
      std::vector<std::array<double, N>> target_intensities;  // per block
      for (std::size_t index = 0; index < points_.size(); index += stride) {
        const HostPoint& hp = points_[index];
        if (!hp.valid[level]) continue;
        const Eigen::Vector3d p_bf = T * hp.p_bk;
        for (int l : cameras_) {
          if (!available[l] || (!options_.cross_view && l != hp.camera)) continue;
          const RigCamera& target = rig_.cameras[l];
          const Eigen::Vector3d p_cl = target.T_cam_body * p_bf;
          if (p_cl.z() < kMinDepth) continue;
          const Eigen::Vector2d uv = intrinsics[l].Project(p_cl);
          if (!intrinsics[l].IsInside(uv, kPatternRadius)) continue;
          PhotometricObservation<N>& obs = blocks.emplace_back(pair_blocks[hp.camera * n + l]);
          obs.host_pixel = hp.pixel;
          obs.host_depth = hp.depth;
          for (int m = 0; m < N; ++m) obs.host_intensities[m] = hp.intensities[level][m];
          if (warp_all || (warp_cross_view && l != hp.camera)) {
            const Eigen::Matrix3d R_cl_cj =
                target.T_cam_body.linear() * T.linear() * rig_.cameras[hp.camera].T_cam_body.linear().transpose();
            obs.WarpPattern(PatternWarp(intrinsics[hp.camera], hp.depth, R_cl_cj, intrinsics[l], p_cl));
          }
          const Brightness& ab = result.brightness[hp.camera][l];
          obs.a = ab.a;
          obs.b = ab.b;
          double r[N];
          if (!obs.Residuals(p_bf, r)) {
            blocks.pop_back();
            continue;
          }
          double sq = 0.0;
          for (int m = 0; m < N; ++m) sq += r[m] * r[m];
          std::array<double, N> targets_m;
          // The target intensity is the residual plus the prediction.
          bool saturated = false;
          for (int m = 0; m < N; ++m) {
            targets_m[m] = r[m] + ab.a * obs.host_intensities[m] + ab.b;
            saturated = saturated || targets_m[m] >= options_.saturation;
          }
          if (saturated) {  // a clipped pixel says nothing about the motion
            blocks.pop_back();
            continue;
          }
          block_rms.push_back(std::sqrt(sq / N));
          target_intensities.push_back(targets_m);
          hosts.push_back(&hp);
          targets.push_back(l);
        }
      }
      // Outliers: blocks far above the typical residual (the threshold adapts
      // to how far the estimate still is from the solution).
      if (!block_rms.empty()) {
        std::vector<double> sorted = block_rms;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double threshold = std::max(options_.outlier_rms, 2.0 * sorted[sorted.size() / 2]);
        std::size_t kept = 0;
        for (std::size_t i = 0; i < blocks.size(); ++i) {
          if (block_rms[i] > threshold) continue;
          if (kept != i) {
            blocks[kept] = blocks[i];
            hosts[kept] = hosts[i];
            targets[kept] = targets[i];
            target_intensities[kept] = target_intensities[i];
          }
          ++kept;
        }
        blocks.resize(kept);
        hosts.resize(kept);
        targets.resize(kept);
        target_intensities.resize(kept);
      }
      lap(&stats.select_ms);
      std::vector<std::vector<std::vector<IntensityPair>>> samples(n, std::vector<std::vector<IntensityPair>>(n));
      {
        Eigen::MatrixXi count = Eigen::MatrixXi::Zero(n, n);
        for (std::size_t i = 0; i < blocks.size(); ++i) count(hosts[i]->camera, targets[i]) += N;
        for (int j = 0; j < n; ++j)
          for (int l = 0; l < n; ++l) samples[j][l].reserve(count(j, l));
      }
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        for (int m = 0; m < N; ++m)
          samples[hosts[i]->camera][targets[i]].push_back({blocks[i].host_intensities[m], target_intensities[i][m]});
      }
      // Brightness per pair from its blocks, then the blocks take it.
      for (int j = 0; j < n; ++j) {
        for (int l = 0; l < n; ++l) {
          if (!samples[j][l].empty())
            result.brightness[j][l] = EstimateBrightness(samples[j][l], result.brightness[j][l], options_.loss_scale);
        }
      }
      // Outside residuals frozen at the start of the solve: the residuals at T
      // under the new brightness, from the target intensities sampled above.
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        const Brightness& ab = result.brightness[hosts[i]->camera][targets[i]];
        blocks[i].a = ab.a;
        blocks[i].b = ab.b;
        std::array<double, N> r;
        for (int m = 0; m < N; ++m) r[m] = target_intensities[i][m] - (ab.a * blocks[i].host_intensities[m] + ab.b);
        blocks[i].SetOutsideResiduals(r);
      }
      lap(&stats.brightness_ms);
      stats.residuals = static_cast<int>(blocks.size());
      if (static_cast<int>(blocks.size()) < options_.min_residuals) break;

      ceres::Problem::Options problem_options;
      problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.enable_fast_removal = false;
      problem_options.disable_all_safety_checks = true;  // the blocks are built right here
      ceres::Problem problem(problem_options);
      problem.AddParameterBlock(x.data(), 7, &manifold);
      if (options_.analytic && options_.square_root_batch) {
        problem.AddResidualBlock(new SquareRootBatch<TrackingResidual<N>>(
                                     std::vector<TrackingResidual<N>>(blocks.begin(), blocks.end()), loss.get()),
                                 nullptr, x.data());
      } else {
        for (const PhotometricObservation<N>& obs : blocks) {
          problem.AddResidualBlock(
              MakeTrackingFactor<N>(obs, options_.analytic ? Differentiation::kAnalytic : Differentiation::kAutomatic)
                  .release(),
              loss.get(), x.data());
        }
      }
      lap(&stats.build_ms);
      ceres::Solver::Options solver_options;
      solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
      solver_options.max_num_iterations = level == levels - 1 ? 2 * options_.iterations_per_solve
                                                               : options_.iterations_per_solve;
      solver_options.num_threads = 1;
      solver_options.minimizer_progress_to_stdout = false;
      solver_options.logging_type = ceres::SILENT;
      solver_options.function_tolerance = options_.function_tolerance;
      solver_options.parameter_tolerance = options_.parameter_tolerance;
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &problem, &summary);
      stats.iterations += static_cast<int>(summary.iterations.size()) - 1;
      const double evaluate_ms =
          1e3 * (summary.residual_evaluation_time_in_seconds + summary.jacobian_evaluation_time_in_seconds);
      const double linear_ms = 1e3 * summary.linear_solver_time_in_seconds;
      stats.evaluate_ms += evaluate_ms;
      stats.linear_solve_ms += linear_ms;
      double solve_ms = 0.0;
      lap(&solve_ms);
      stats.solver_other_ms += solve_ms - evaluate_ms - linear_ms;
      // RMSE per pattern pixel over the blocks at the solution.
      // Explained variance per pair: 1 - sum r^2 / sum (target - pair mean)^2.
      double sq = 0.0;
      int inliers = 0;
      const Eigen::Isometry3d T_new = PoseFromArray(x.data());
      Eigen::MatrixXd pair_sum = Eigen::MatrixXd::Zero(n, n), pair_sq = pair_sum, pair_count = pair_sum;
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        double r[N];
        blocks[i].Residuals(Eigen::Vector3d(T_new * hosts[i]->p_bk), r);
        double block_sq = 0.0;
        for (int m = 0; m < N; ++m) {
          block_sq += r[m] * r[m];
          const double target = r[m] + blocks[i].a * blocks[i].host_intensities[m] + blocks[i].b;
          pair_sum(hosts[i]->camera, targets[i]) += target;
          pair_sq(hosts[i]->camera, targets[i]) += target * target;
        }
        pair_count(hosts[i]->camera, targets[i]) += N;
        sq += block_sq;
        inliers += block_sq <= N * 4.0 * options_.loss_scale * options_.loss_scale;
      }
      double spread = 0.0;  // sum over pairs of (target - pair mean)^2
      for (int j = 0; j < n; ++j)
        for (int l = 0; l < n; ++l)
          if (pair_count(j, l) > 0) spread += pair_sq(j, l) - pair_sum(j, l) * pair_sum(j, l) / pair_count(j, l);
      result.explained_variance = spread > 0.0 ? 1.0 - sq / spread : 0.0;
      stats.rmse = std::sqrt(sq / (N * blocks.size()));
      result.inlier_fraction = static_cast<double>(inliers) / blocks.size();
      result.pair_residuals = Eigen::MatrixXi::Zero(n, n);
      for (std::size_t i = 0; i < blocks.size(); ++i) ++result.pair_residuals(hosts[i]->camera, targets[i]);
    }
    stats.time_ms = Millis(level_start);
    result.iterations += stats.iterations;
    result.levels.push_back(stats);
  }
  result.T_cur_kf = PoseFromArray(x.data());
  result.time_ms = Millis(start);
  const TrackingLevelStats& finest = result.levels.back();
  result.rmse = finest.rmse;
  result.residuals = finest.residuals;
  if (finest.level != 0 || finest.residuals < options_.min_residuals) {
    result.failure = "too few residuals (" + std::to_string(finest.residuals) + ")";
  } else if (!(finest.rmse <= options_.max_rmse)) {
    result.failure = "RMSE too high (" + std::to_string(finest.rmse) + ")";
  } else if (result.inlier_fraction < options_.min_inlier_fraction) {
    result.failure = "too few inliers (" + std::to_string(result.inlier_fraction) + ")";
  } else if (!(result.explained_variance >= options_.min_explained_variance)) {
    result.failure = "the keyframe does not explain the images (explained variance " +
                     std::to_string(result.explained_variance) + ")";
  } else {
    result.success = true;
  }
  return result;
}

TrackingResult Tracker::Track(const std::vector<ImagePyramid>& current, const Eigen::Isometry3d& initial) const {
  return options_.pattern_size == 8 ? TrackImpl<8>(current, initial) : TrackImpl<1>(current, initial);
}

TrackingResult Tracker::TrackWithGuesses(const std::vector<ImagePyramid>& current,
                                         const std::vector<Eigen::Isometry3d>& guesses, double good_rmse) const {
  CHECK(!guesses.empty());
  TrackingResult best;
  bool have_success = false;
  for (int g = 0; g < static_cast<int>(guesses.size()); ++g) {
    TrackingResult r = Track(current, guesses[g]);
    r.guess = g;
    if (r.success && r.rmse <= good_rmse) return r;
    if (r.success && (!have_success || r.rmse < best.rmse)) {
      best = r;
      have_success = true;
    } else if (!have_success) {
      best = r;
    }
  }
  return best;
}

std::vector<Eigen::Isometry3d> TrackingGuesses(const Eigen::Isometry3d& prediction, double angle_rad) {
  std::vector<Eigen::Isometry3d> guesses = {prediction, Eigen::Isometry3d::Identity()};
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d phi = Eigen::Vector3d::Zero();
      phi[axis] = sign * angle_rad;
      guesses.push_back(prediction * MakeIsometry(SO3ExpQuaternion(phi), Eigen::Vector3d::Zero()));
    }
  }
  return guesses;
}

}  // namespace pdlvo
