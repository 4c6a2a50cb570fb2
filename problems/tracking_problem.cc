#include "problems/tracking_problem.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "factors/loss_factory.h"
#include "geometry/pose_manifold.h"

namespace pdlvo {
namespace {

BlockForm FormOf(const TrackingOptions& options) {
  if (!options.analytic) return BlockForm::kAutomatic;
  return options.square_root_batch ? BlockForm::kSquareRootBatch : BlockForm::kAnalytic;
}

// The host samples of the keyframe's points in the cameras in use,
// [level][point] (empty where the pattern leaves the host image or mask),
// weighted by the host gradient with GradientWeight(gradient_weights[level]).
template <int N>
std::vector<std::vector<std::optional<HostSample<N>>>> SampleKeyframe(
    const std::vector<DepthPoint>& points, const std::vector<std::vector<CameraView>>& views,
    const std::vector<int>& cameras, const std::vector<double>& gradient_weights) {
  std::vector<const DepthPoint*> used;
  for (const DepthPoint& dp : points) {
    if (std::find(cameras.begin(), cameras.end(), dp.camera) == cameras.end()) continue;
    if (views[0][dp.camera].available) used.push_back(&dp);
  }
  std::vector<std::vector<std::optional<HostSample<N>>>> hosts(views.size());
  for (std::size_t k = 0; k < views.size(); ++k) {
    const int level = static_cast<int>(k);
    hosts[k].resize(used.size());
    for (std::size_t index = 0; index < used.size(); ++index) {
      const DepthPoint& dp = *used[index];
      HostSample<N> sample;
      if (SampleHost(views[k][dp.camera], dp.camera, dp.pixel, DepthAtLevel(dp, level), level,
                     gradient_weights[k], &sample))
        hosts[k][index] = sample;
    }
  }
  return hosts;
}

// The candidate blocks of every `stride`-th keyframe point (`hosts`, at the
// level of the views) at the estimate T (current body <- keyframe body): each
// point in every current camera in use, or in its own alone without
// cross_view. Their pair is keyframe camera * n + current camera.
template <int N>
std::vector<PhotometricBlock<N>> SelectCandidates(
    const std::vector<std::optional<HostSample<N>>>& hosts, int stride, const std::vector<CameraView>& keyframe_views,
    const std::vector<CameraView>& views, const std::vector<int>& cameras, const Eigen::Isometry3d& T,
    const TrackingOptions& options) {
  const int n = static_cast<int>(views.size());
  const bool warp_all = options.pattern_warp == "all";
  const bool warp_cross_view = options.pattern_warp == "cross_view";
  std::vector<Eigen::Isometry3d> T_cam_kf(n);  // current camera <- keyframe body, per camera
  for (int l : cameras) T_cam_kf[l] = views[l].T_cam_body * T;
  std::vector<PhotometricBlock<N>> blocks;
  blocks.reserve(2 * (hosts.size() / stride + 1));
  for (std::size_t index = 0; index < hosts.size(); index += stride) {
    const std::optional<HostSample<N>>& host = hosts[index];
    if (!host) continue;
    for (int l : cameras) {
      if (!views[l].available || (!options.cross_view && l != host->camera)) continue;
      const bool warp = warp_all || (warp_cross_view && l != host->camera);
      AddCandidate(*host, keyframe_views[host->camera], views[l], T_cam_kf[l], warp, options.saturation, 0, 1,
                   host->camera * n + l, static_cast<int>(index), &blocks);
    }
  }
  return blocks;
}

// The level's figures at its solution T (target body <- keyframe body) over
// the blocks of its last solve: RMSE per pattern pixel, inliers, and per
// camera pair the blocks, their RMSE and inliers; the explained variance is
// 1 - sum r^2 / sum (target - pair mean)^2 over the pairs. The figures are in
// intensity units: with `weighted` (the level's pattern pixels carry gradient
// weights) each residual is divided by its weight; otherwise the weights are 1.
// Compiled with every call inlined into it (flatten): it samples every block
// of the level once more, and the sampling's calls would not be inlined
// otherwise (docs/measurements.md).
template <int N>
__attribute__((flatten)) void Summarise(const std::vector<PhotometricBlock<N>>& blocks,
                                        const std::vector<std::vector<std::optional<HostSample<N>>>>& hosts, int level,
                                        bool weighted, const Eigen::Isometry3d& T, int n, double loss_scale,
                                        TrackingLevelStats* stats, TrackingResult* result) {
  double sq = 0.0;
  int inliers = 0, same_camera = 0, same_camera_inliers = 0;
  Eigen::VectorXd pair_sum = Eigen::VectorXd::Zero(n * n), pair_sq = pair_sum, pair_count = pair_sum;
  Eigen::VectorXd pair_residual_sq = pair_sum, pair_inliers = pair_sum;
  for (const PhotometricBlock<N>& b : blocks) {
    double r[N];
    b.obs.Residuals(Eigen::Vector3d(T * hosts[level][b.point]->p_body), r);
    // The block's sums first, then the pair's (one dependent addition each).
    double block_sq = 0.0, target_sum = 0.0, target_sq = 0.0;
    for (int m = 0; m < N; ++m) {
      if (weighted) r[m] /= b.obs.weights[m];
      block_sq += r[m] * r[m];
      const double target = r[m] + b.obs.a * b.obs.host_intensities[m] + b.obs.b;
      target_sum += target;
      target_sq += target * target;
    }
    pair_sum[b.pair] += target_sum;
    pair_sq[b.pair] += target_sq;
    pair_count[b.pair] += N;
    sq += block_sq;
    const bool inlier = block_sq <= N * 4.0 * loss_scale * loss_scale;
    inliers += inlier;
    if (b.pair % (n + 1) == 0) {  // pair = keyframe camera * n + current camera
      ++same_camera;
      same_camera_inliers += inlier;
    }
    pair_residual_sq[b.pair] += block_sq;
    pair_inliers[b.pair] += inlier;
  }
  double spread = 0.0;  // sum over pairs of (target - pair mean)^2
  for (int p = 0; p < n * n; ++p)
    if (pair_count[p] > 0) spread += pair_sq[p] - pair_sum[p] * pair_sum[p] / pair_count[p];
  result->explained_variance = spread > 0.0 ? 1.0 - sq / spread : 0.0;
  stats->rmse = std::sqrt(sq / (N * blocks.size()));
  result->inlier_fraction = static_cast<double>(inliers) / blocks.size();
  result->same_camera_inlier_fraction =
      same_camera > 0 ? static_cast<double>(same_camera_inliers) / same_camera : 0.0;
  result->pair_residuals = Eigen::MatrixXi::Zero(n, n);
  result->pair_rmse = Eigen::MatrixXd::Zero(n, n);
  result->pair_inlier_fraction = Eigen::MatrixXd::Zero(n, n);
  for (int p = 0; p < n * n; ++p) {
    const int count = static_cast<int>(pair_count[p]) / N;
    result->pair_residuals(p / n, p % n) = count;
    if (count == 0) continue;
    result->pair_rmse(p / n, p % n) = std::sqrt(pair_residual_sq[p] / pair_count[p]);
    result->pair_inlier_fraction(p / n, p % n) = pair_inliers[p] / count;
  }
}

}  // namespace

Tracker::Tracker(const Rig& rig, const TrackingOptions& options)
    : rig_(rig), options_(options), form_(FormOf(options)) {
  CHECK(options.pattern_size == 8 || options.pattern_size == 1) << "pattern_size must be 8 or 1";
  CHECK(options.pattern_warp == "none" || options.pattern_warp == "cross_view" || options.pattern_warp == "all")
      << "pattern_warp must be none, cross_view or all, not " << options.pattern_warp;
  selection_.loss_scale = options.loss_scale;
  selection_.outlier_rms = options.outlier_rms;
  selection_.adaptive_outliers = true;
  selection_.saturation = options.saturation;
  selection_.brightness = ParseBrightnessMode(options.brightness);
  cameras_ = options.cameras;
  if (cameras_.empty()) {
    for (int c = 0; c < rig.num_cameras(); ++c) cameras_.push_back(c);
  }
  for (int c : cameras_) CHECK(c >= 0 && c < rig.num_cameras()) << "camera " << c << " is not in the rig";
  masks_ = RigMaskPyramids(rig, options.max_levels);
  brightness_.assign(rig.num_cameras() * rig.num_cameras(), Brightness());
}

void Tracker::SetBrightness(const std::vector<std::vector<Brightness>>& brightness) {
  const int n = rig_.num_cameras();
  CHECK_EQ(static_cast<int>(brightness.size()), n);
  for (int j = 0; j < n; ++j) {
    CHECK_EQ(static_cast<int>(brightness[j].size()), n);
    for (int l = 0; l < n; ++l) brightness_[j * n + l] = brightness[j][l];
  }
}

void Tracker::SetKeyframe(const std::vector<ImagePyramid>& pyramids, const std::vector<DepthPoint>& points,
                          const Vector6d& twist) {
  CHECK_EQ(static_cast<int>(pyramids.size()), rig_.num_cameras());
  levels_ = options_.max_levels;
  for (const ImagePyramid& p : pyramids) {
    if (p.num_levels() > 0) levels_ = std::min(levels_, p.num_levels());
  }
  keyframe_pyramids_ = pyramids;
  const std::vector<Eigen::Isometry3d> extrinsics = CaptureExtrinsics(rig_, twist);
  keyframe_views_.clear();
  for (int k = 0; k < levels_; ++k)
    keyframe_views_.push_back(MakeViews(rig_, keyframe_pyramids_, masks_, extrinsics, cameras_, k));
  std::vector<double> gradient_weights;
  for (int k = 0; k < levels_; ++k) gradient_weights.push_back(GradientWeightAt(k));
  hosts8_.clear();
  hosts1_.clear();
  if (options_.pattern_size == 8) {
    hosts8_ = SampleKeyframe<8>(points, keyframe_views_, cameras_, gradient_weights);
  } else {
    hosts1_ = SampleKeyframe<1>(points, keyframe_views_, cameras_, gradient_weights);
  }
  std::fill(brightness_.begin(), brightness_.end(), Brightness());
}

double Tracker::GradientWeightAt(int level) const {
  return level < options_.single_selection_below ? options_.gradient_weight : 0.0;
}

template <int N>
TrackingResult Tracker::TrackImpl(const std::vector<ImagePyramid>& current, const Eigen::Isometry3d& initial,
                                  const Vector6d& twist, const HostSamples<N>& hosts) const {
  CHECK_EQ(static_cast<int>(current.size()), rig_.num_cameras());
  const auto start = std::chrono::steady_clock::now();
  const int n = rig_.num_cameras();
  TrackingResult result;
  // The finest level's Summarise fills these; a track that stops before it
  // keeps them n x n and empty.
  result.pair_residuals = Eigen::MatrixXi::Zero(n, n);
  result.pair_rmse = Eigen::MatrixXd::Zero(n, n);
  result.pair_inlier_fraction = Eigen::MatrixXd::Zero(n, n);
  std::vector<Brightness> brightness = brightness_;
  Eigen::Matrix<double, 7, 1> x = PoseToVector(initial);
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options_.loss, options_.loss_scale, N);
  PoseManifold manifold;  // not owned by the problems below
  int levels = levels_;
  for (int c : cameras_) {
    if (current[c].num_levels() > 0) levels = std::min(levels, current[c].num_levels());
  }
  const std::vector<Eigen::Isometry3d> extrinsics = CaptureExtrinsics(rig_, twist);
  for (int level = levels - 1; level >= 0; --level) {
    const auto level_start = std::chrono::steady_clock::now();
    TrackingLevelStats stats;
    stats.level = level;
    const std::vector<CameraView> views = MakeViews(rig_, current, masks_, extrinsics, cameras_, level);
    const std::vector<CameraView>& keyframe_views = keyframe_views_[level];
    const int passes = level < options_.single_selection_below ? 1 : options_.reselections;
    std::vector<PhotometricBlock<N>> solved;  // the blocks of the level's last solve
    for (int pass = 0; pass < passes; ++pass) {
      auto phase_start = std::chrono::steady_clock::now();
      // Adds the time since the last call to *ms.
      const auto lap = [&phase_start](double* ms) {
        *ms += ElapsedMs(phase_start);
        phase_start = std::chrono::steady_clock::now();
      };
      const int stride = std::min(1 << level, std::max(1, options_.max_coarse_stride));
      std::vector<PhotometricBlock<N>> blocks =
          SelectCandidates(hosts[level], stride, keyframe_views, views, cameras_, PoseFromArray(x.data()), options_);
      lap(&stats.select_ms);
      FinishSelection(selection_, true, &blocks, &brightness);
      lap(&stats.brightness_ms);
      stats.residuals = static_cast<int>(blocks.size());
      if (static_cast<int>(blocks.size()) < options_.min_residuals) break;

      ceres::Problem::Options problem_options;
      problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      problem_options.enable_fast_removal = false;
      problem_options.disable_all_safety_checks = true;  // the blocks are built right here
      ceres::Problem problem(problem_options);
      problem.AddParameterBlock(x.data(), 7, &manifold);
      std::vector<std::unique_ptr<ceres::CostFunction>> factors;
      AddBlocks(blocks, form_, loss.get(), {nullptr, x.data()}, &problem, &factors);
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
      solved = std::move(blocks);
    }
    if (level > 0 && !options_.coarse_level_statistics) {
      stats.rmse = std::numeric_limits<double>::quiet_NaN();
    } else if (!solved.empty()) {
      Summarise(solved, hosts, level, GradientWeightAt(level) > 0.0, PoseFromArray(x.data()), n, options_.loss_scale,
                &stats, &result);
    }
    stats.time_ms = ElapsedMs(level_start);
    result.iterations += stats.iterations;
    result.levels.push_back(stats);
  }
  result.T_cur_kf = PoseFromArray(x.data());
  result.time_ms = ElapsedMs(start);
  result.brightness.assign(n, std::vector<Brightness>(n));
  for (int p = 0; p < n * n; ++p) result.brightness[p / n][p % n] = brightness[p];
  const TrackingLevelStats& finest = result.levels.back();
  result.rmse = finest.rmse;
  result.residuals = finest.residuals;
  result.failure = TrackingVerdict(result, options_);
  result.success = result.failure.empty();
  return result;
}

std::string TrackingVerdict(const TrackingResult& result, const TrackingOptions& options) {
  if (result.levels.empty() || result.levels.back().level != 0 || result.residuals < options.min_residuals)
    return "too few residuals (" + std::to_string(result.residuals) + ")";
  if (!(result.rmse <= options.max_rmse)) return "RMSE too high (" + std::to_string(result.rmse) + ")";
  if (std::max(result.inlier_fraction, result.same_camera_inlier_fraction) < options.min_inlier_fraction)
    return "too few inliers (" + std::to_string(result.inlier_fraction) + ", of the same-camera blocks " +
           std::to_string(result.same_camera_inlier_fraction) + ")";
  if (!(result.explained_variance >= options.min_explained_variance))
    return "the keyframe does not explain the images (explained variance " +
           std::to_string(result.explained_variance) + ")";
  return "";
}

TrackingResult Tracker::Track(const std::vector<ImagePyramid>& current, const Eigen::Isometry3d& initial,
                              const Vector6d& twist) const {
  CHECK(!keyframe_views_.empty()) << "Track before SetKeyframe";
  return options_.pattern_size == 8 ? TrackImpl<8>(current, initial, twist, hosts8_)
                                    : TrackImpl<1>(current, initial, twist, hosts1_);
}

TrackingResult Tracker::TrackWithGuesses(const std::vector<ImagePyramid>& current,
                                         const std::vector<Eigen::Isometry3d>& guesses, double good_rmse,
                                         const Vector6d& twist) const {
  CHECK(!guesses.empty());
  TrackingResult best;
  bool have_success = false;
  for (int g = 0; g < static_cast<int>(guesses.size()); ++g) {
    TrackingResult r = Track(current, guesses[g], twist);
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

namespace {

// The prediction, zero motion and the prediction turned by +- angle_rad about
// each axis.
std::vector<Eigen::Isometry3d> AroundPrediction(const Eigen::Isometry3d& prediction, double angle_rad) {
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

// `candidates` in order without exact repeats, which would only track again:
// a prediction of zero motion is the second guess, and after a keyframe the
// previous frame is too (and before the first step is measured, the step).
std::vector<Eigen::Isometry3d> WithoutRepeats(const std::vector<Eigen::Isometry3d>& candidates) {
  std::vector<Eigen::Isometry3d> guesses;
  for (const Eigen::Isometry3d& c : candidates) {
    const bool repeat = std::any_of(guesses.begin(), guesses.end(),
                                    [&c](const Eigen::Isometry3d& g) { return g.matrix() == c.matrix(); });
    if (!repeat) guesses.push_back(c);
  }
  return guesses;
}

}  // namespace

std::vector<Eigen::Isometry3d> TrackingGuesses(const Eigen::Isometry3d& prediction, double angle_rad) {
  return WithoutRepeats(AroundPrediction(prediction, angle_rad));
}

std::vector<Eigen::Isometry3d> TrackingGuesses(const Eigen::Isometry3d& last, const Eigen::Isometry3d& step,
                                               double angle_rad) {
  std::vector<Eigen::Isometry3d> candidates = AroundPrediction(step * last, angle_rad);
  candidates.push_back(SE3Exp(0.5 * SE3Log(step)) * last);
  candidates.push_back(step * step * last);
  candidates.push_back(last);
  return WithoutRepeats(candidates);
}

}  // namespace pdlvo
