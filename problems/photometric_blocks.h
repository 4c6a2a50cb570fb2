#pragma once
// The photometric blocks both problems are made of (docs/design.md 4.1-4.3): the
// one place that decides which (host point, target camera) blocks exist at a
// pose estimate, what brightness each pair of views shares, which blocks are
// outliers, and how the blocks reach a ceres::Problem.
//
// A block joins a point of a host view (one camera of one frame) to a target
// view. Views carry the camera's image and mask at the pyramid level in use
// and the camera's extrinsic at its capture time (CaptureExtrinsics), fixed
// inside the block like the rig's extrinsic, so the cost functions stay
// parameterised by body poses alone.
//
// Per selection: candidates are the blocks whose pattern lands inside the
// target image and its mask, in front of the camera, with no saturated pixel;
// then each pair's brightness is re-estimated from its candidates, starting
// from its previous estimate; then blocks whose residual under that
// brightness is far above the typical one are left out; the rest keep their
// residuals at the estimate as what leaving the image costs during the solve
// (PhotometricObservation::SetOutsideResiduals).
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <glog/logging.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "camera/rig.h"
#include "factors/photometric_factor.h"
#include "factors/square_root_batch.h"
#include "image/image_pyramid.h"
#include "image/image_sampler.h"
#include "problems/brightness.h"

namespace pdlvo {

// Pattern pixels must stay this far inside the images for interpolation.
constexpr double kPatternRadius = 2.0;

inline double ElapsedMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// How blocks reach Ceres: one residual block per observation with analytic
// or automatic derivatives (the loss applied by Ceres), or the square-root
// batch of each pose pair (factors/square_root_batch.h, analytic, the loss
// applied inside).
enum class BlockForm { kAnalytic, kAutomatic, kSquareRootBatch };

// "analytic", "autodiff", "batch"; anything else is a programmer error.
BlockForm ParseBlockForm(const std::string& name);
const char* BlockFormName(BlockForm form);

// How a pair's brightness (a, b) is found: estimated per selection, or held
// at (1, 0) (the ablation without brightness compensation).
enum class BrightnessMode { kEstimated, kFixed };
BrightnessMode ParseBrightnessMode(const std::string& name);  // "estimated", "fixed"

struct BlockSelectionOptions {
  double loss_scale = 9.0;     // per pattern pixel: the brightness fit's Huber threshold
  double outlier_rms = 30.0;   // per-pixel RMS above which a block is left out
  // With `adaptive_outliers`, the threshold is max(outlier_rms, 2 x median
  // block RMS), for estimates still far from the solution; otherwise fixed,
  // so that a block's selection does not depend on the others.
  bool adaptive_outliers = true;
  double saturation = 250.0;   // blocks with a target pattern pixel at or above this are left out
  BrightnessMode brightness = BrightnessMode::kEstimated;
};

// Every camera's mask at every pyramid level (2x2, a pixel valid only where
// all four children are); an empty list where the camera has no mask.
std::vector<std::vector<cv::Mat1b>> RigMaskPyramids(const Rig& rig, int num_levels);

// One camera of one frame at one pyramid level, as the blocks see it.
struct CameraView {
  bool available = false;          // the frame has this camera's image at this level
  ImageSampler image;              // views the pyramid level, which must outlive the blocks
  const cv::Mat1b* mask = nullptr;  // at this level; nullptr: every pixel valid
  PinholeCamera intrinsics;        // at this level
  PinholeCamera intrinsics0;       // at level 0 (host pixels and depths are given there)
  Eigen::Isometry3d T_cam_body = Eigen::Isometry3d::Identity();  // at the capture time
};

// The views of one frame's cameras at `level`: `T_cam_body` per camera (from
// CaptureExtrinsics), `masks` from RigMaskPyramids; cameras outside `in_use`
// or without the level are unavailable.
std::vector<CameraView> MakeViews(const Rig& rig, const std::vector<ImagePyramid>& pyramids,
                                  const std::vector<std::vector<cv::Mat1b>>& masks,
                                  const std::vector<Eigen::Isometry3d>& T_cam_body, const std::vector<int>& in_use,
                                  int level);

// DSO's 8-pixel pattern or the single pixel.
template <int N>
Pattern<N> PatternOf();
template <>
inline Pattern<8> PatternOf<8>() {
  return DsoPattern8();
}
template <>
inline Pattern<1> PatternOf<1>() {
  return SinglePixelPattern();
}

// The host side of a block: a point of a host view with its pattern's
// intensities at the level in use.
template <int N>
struct HostSample {
  int camera = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // level 0
  double depth = 1.0;                               // z in the host camera at its capture time
  Eigen::Vector3d p_body = Eigen::Vector3d::Zero();  // in the host body frame at the frame's time
  std::array<double, N> intensities{};
  // GradientWeight of each pattern pixel (positive: the problems divide by it).
  std::array<double, N> weights = PhotometricObservation<N>::UnitWeights();
};

// The host sample of a point in `view` at `level`, its pattern pixels
// weighted by GradientWeight(gradient_weight, host gradient) (0: unweighted);
// false where a pattern pixel leaves the host image or its mask.
template <int N>
bool SampleHost(const CameraView& view, int camera, const Eigen::Vector2d& pixel, double depth, int level,
                double gradient_weight, HostSample<N>* sample) {
  const Pattern<N> pattern = PatternOf<N>();
  const Eigen::Vector2d uk = PinholeCamera::ToLevel(pixel, level);
  for (int m = 0; m < N; ++m) {
    const Eigen::Vector2d q = uk + pattern[m].template cast<double>();
    if (!view.image.InBounds(q.x(), q.y())) return false;
    if (view.mask != nullptr && !BilinearTapsValid(*view.mask, q.x(), q.y())) return false;
    double du, dv;
    view.image.Evaluate(q.x(), q.y(), &sample->intensities[m], &du, &dv);
    sample->weights[m] = GradientWeight(gradient_weight, du, dv);
  }
  sample->camera = camera;
  sample->pixel = pixel;
  sample->depth = depth;
  sample->p_body = view.T_cam_body.inverse() * view.intrinsics0.Unproject(pixel, depth);
  return true;
}

// A selected residual block and what the selection knows about it.
template <int N>
struct PhotometricBlock {
  PhotometricObservation<N> obs;
  int host_pose = 0, target_pose = 0;  // the caller's pose indices (AddBlocks)
  int pair = 0;                        // index of the brightness this block shares
  int point = 0;                       // the caller's index of the host point
  std::array<double, N> target_values{};  // target intensities at the selection's estimate
  double rms = 0.0;                    // per-pixel RMS residual, under the pair's brightness
};

// The candidate block of `host` in `target`, whose camera sees the host
// body frame at T_tcam_hb (target camera <- host body: the target view's
// T_cam_body times target body <- host body, composed by the caller once for
// all its points), appended to `blocks`; false (nothing appended) where the
// pattern leaves the target image or its mask, the point is behind the
// camera, or a target pixel is saturated. With `warp`, the pattern is warped
// into the target (PatternWarp). Brightness is set later (FinishSelection).
template <int N>
bool AddCandidate(const HostSample<N>& host, const CameraView& host_view, const CameraView& target,
                  const Eigen::Isometry3d& T_tcam_hb, bool warp, double saturation, int host_pose, int target_pose,
                  int pair, int point, std::vector<PhotometricBlock<N>>* blocks) {
  const Eigen::Vector3d p_cam = T_tcam_hb * host.p_body;
  if (p_cam.z() < kMinDepth) return false;
  const Eigen::Vector2d uv = target.intrinsics.Project(p_cam);
  if (!target.intrinsics.IsInside(uv, kPatternRadius)) return false;
  PhotometricBlock<N>& block = blocks->emplace_back();
  PhotometricObservation<N>& obs = block.obs;
  obs.host_pixel = host.pixel;
  obs.host_depth = host.depth;
  obs.host_camera = host_view.intrinsics0;
  obs.T_hostcam_body = host_view.T_cam_body;
  obs.host_intensities = host.intensities;
  obs.T_targetcam_body = target.T_cam_body;
  obs.target_camera = target.intrinsics;
  obs.target_image = &target.image;
  obs.target_mask = target.mask;
  obs.offsets = PatternOf<N>();
  if (warp) {
    const Eigen::Matrix3d R_target_host = T_tcam_hb.linear() * host_view.T_cam_body.linear().transpose();
    obs.WarpPattern(PatternWarp(host_view.intrinsics, host.depth, R_target_host, target.intrinsics, p_cam));
  }
  // With a = 1, b = 0 the residuals are target - host.
  obs.a = 1.0;
  obs.b = 0.0;
  double r[N];
  bool usable = obs.ResidualsInCamera(p_cam, r, nullptr, nullptr);
  for (int m = 0; m < N && usable; ++m) {
    block.target_values[m] = r[m] + host.intensities[m];
    usable = block.target_values[m] < saturation;  // a clipped pixel says nothing about the motion
  }
  if (!usable) {
    blocks->pop_back();
    return false;
  }
  obs.weights = host.weights;  // after the target values, which are unweighted intensities
  block.host_pose = host_pose;
  block.target_pose = target_pose;
  block.pair = pair;
  block.point = point;
  return true;
}

// The pattern intensities of a set of blocks laid out pair by pair in two
// arrays (a counting sort), so that each pair's brightness fit and each
// block's RMS read contiguous memory instead of the blocks themselves.
struct PairSamples {
  std::vector<int> begin;  // [pair]: the pair's first sample; the last entry is the end
  std::vector<int> start;  // [block]: the block's first sample (its N samples follow)
  std::vector<int> pair;   // [block]
  std::vector<double> host, target;
};

// The samples of `blocks`, whose pairs are below `pairs`.
template <int N>
PairSamples SamplesByPair(int pairs, const std::vector<PhotometricBlock<N>>& blocks) {
  PairSamples out;
  out.begin.assign(pairs + 1, 0);
  out.start.resize(blocks.size());
  out.pair.resize(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    CHECK(blocks[i].pair >= 0 && blocks[i].pair < pairs) << "block of an unknown pair";
    out.pair[i] = blocks[i].pair;
    out.begin[blocks[i].pair + 1] += N;
  }
  for (int p = 0; p < pairs; ++p) out.begin[p + 1] += out.begin[p];
  out.host.resize(out.begin[pairs]);
  out.target.resize(out.begin[pairs]);
  std::vector<int> next(out.begin.begin(), out.begin.end() - 1);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const int k = next[out.pair[i]];
    out.start[i] = k;
    for (int m = 0; m < N; ++m) {
      out.host[k + m] = blocks[i].obs.host_intensities[m];
      out.target[k + m] = blocks[i].target_values[m];
    }
    next[out.pair[i]] += N;
  }
  return out;
}

// The samples of the blocks i with keep[i], in the same layout (their order
// within each pair kept).
template <int N>
PairSamples KeptSamples(const PairSamples& all, const std::vector<char>& keep) {
  const int pairs = static_cast<int>(all.begin.size()) - 1;
  PairSamples out;
  out.begin.assign(pairs + 1, 0);
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) out.begin[all.pair[i] + 1] += N;
  for (int p = 0; p < pairs; ++p) out.begin[p + 1] += out.begin[p];
  out.host.resize(out.begin[pairs]);
  out.target.resize(out.begin[pairs]);
  std::vector<int> next(out.begin.begin(), out.begin.end() - 1);
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) continue;
    const int k = next[all.pair[i]];
    std::copy_n(all.host.begin() + all.start[i], N, out.host.begin() + k);
    std::copy_n(all.target.begin() + all.start[i], N, out.target.begin() + k);
    out.start.push_back(k);
    out.pair.push_back(all.pair[i]);
    next[all.pair[i]] += N;
  }
  return out;
}

// The brightness of every pair that has samples, re-estimated starting from
// its current value.
inline void EstimatePairBrightness(const BlockSelectionOptions& options, const PairSamples& samples,
                                   std::vector<Brightness>* brightness) {
  for (std::size_t p = 0; p + 1 < samples.begin.size(); ++p) {
    const int first = samples.begin[p], count = samples.begin[p + 1] - first;
    if (count > 0)
      (*brightness)[p] = EstimateBrightness(samples.host.data() + first, samples.target.data() + first, count,
                                            (*brightness)[p], options.loss_scale);
  }
}

// Each block's per-pixel RMS residual under its pair's brightness.
template <int N>
std::vector<double> BlockRms(const std::vector<Brightness>& brightness, const PairSamples& samples) {
  std::vector<double> rms(samples.start.size());
  for (std::size_t i = 0; i < rms.size(); ++i) {
    const Brightness& ab = brightness[samples.pair[i]];
    const double* host = samples.host.data() + samples.start[i];
    const double* target = samples.target.data() + samples.start[i];
    double sq = 0.0;
    for (int m = 0; m < N; ++m) {
      const double r = target[m] - (ab.a * host[m] + ab.b);
      sq += r * r;
    }
    rms[i] = std::sqrt(sq / N);
  }
  return rms;
}

// Re-estimates the brightness of every pair from its candidates (with
// `estimate` and BrightnessMode::kEstimated; otherwise the brightness is used
// as it is, or (1, 0) when fixed), leaves out the outliers under it (keeping
// the order of the rest), re-estimates the brightness from the inliers, then
// gives the blocks their pair's brightness and RMS and freezes what leaving
// the image costs at the residuals of this estimate.
template <int N>
void FinishSelection(const BlockSelectionOptions& options, bool estimate, std::vector<PhotometricBlock<N>>* blocks,
                     std::vector<Brightness>* brightness) {
  const bool estimated = estimate && options.brightness == BrightnessMode::kEstimated;
  if (options.brightness == BrightnessMode::kFixed) std::fill(brightness->begin(), brightness->end(), Brightness());
  PairSamples samples = SamplesByPair<N>(static_cast<int>(brightness->size()), *blocks);
  if (estimated) EstimatePairBrightness(options, samples, brightness);
  std::vector<double> rms = BlockRms<N>(*brightness, samples);
  double threshold = options.outlier_rms;
  if (options.adaptive_outliers && !rms.empty()) {
    std::vector<double> sorted = rms;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    threshold = std::max(threshold, 2.0 * sorted[sorted.size() / 2]);
  }
  std::vector<char> keep(rms.size());
  for (std::size_t i = 0; i < rms.size(); ++i) keep[i] = rms[i] <= threshold;
  if (estimated) {
    samples = KeptSamples<N>(samples, keep);
    EstimatePairBrightness(options, samples, brightness);
    rms = BlockRms<N>(*brightness, samples);
  } else {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) rms[kept++] = rms[i];
    rms.resize(kept);
  }
  // The inliers moved to the front in their order, then finished.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (!keep[i]) continue;
    if (kept != i) (*blocks)[kept] = std::move((*blocks)[i]);
    PhotometricBlock<N>& b = (*blocks)[kept];
    const Brightness& ab = (*brightness)[b.pair];
    b.rms = rms[kept];
    b.obs.a = ab.a;
    b.obs.b = ab.b;
    std::array<double, N> r;
    for (int m = 0; m < N; ++m)
      r[m] = b.obs.weights[m] * (b.target_values[m] - (ab.a * b.obs.host_intensities[m] + ab.b));
    b.obs.SetOutsideResiduals(r);
    ++kept;
  }
  blocks->erase(blocks->begin() + kept, blocks->end());
}

// The blocks ordered by pair, each pair's in their given order (a counting sort).
template <int N>
std::vector<const PhotometricBlock<N>*> OrderedByPair(const std::vector<const PhotometricBlock<N>*>& blocks) {
  int pairs = 0;
  for (const PhotometricBlock<N>* b : blocks) pairs = std::max(pairs, b->pair + 1);
  std::vector<int> next(pairs + 1, 0);
  for (const PhotometricBlock<N>* b : blocks) ++next[b->pair + 1];
  for (int p = 0; p < pairs; ++p) next[p + 1] += next[p];
  std::vector<const PhotometricBlock<N>*> ordered(blocks.size());
  for (const PhotometricBlock<N>* b : blocks) ordered[next[b->pair]++] = b;
  return ordered;
}

// Adds the blocks to `problem` in `form` with `loss` (not owned; the batch
// applies it inside). `poses[i]` is the parameter block of pose index i
// (7 doubles, already in the problem). A null host pose means the host frame
// is the reference: the block is then over its target pose alone, which is
// T_target_host (tracking); otherwise over (T_w_host, T_w_target) (BA).
// The cost functions go to `owned`: the problem must not take ownership.
// `first_estimates`, empty or one per pose index: the pose (storage, read
// here) at which BA blocks take their geometric Jacobians (BAResidual), null
// for the current estimate; not with automatic derivatives. The batches view
// the blocks' observations: `blocks` must outlive the problem.
template <int N>
void AddBlocks(const std::vector<PhotometricBlock<N>>& blocks, BlockForm form, ceres::LossFunction* loss,
               const std::vector<double*>& poses, ceres::Problem* problem,
               std::vector<std::unique_ptr<ceres::CostFunction>>* owned,
               const std::vector<const double*>& first_estimates = {}) {
  const auto first_estimates_of = [&](int host, int target) -> std::array<const double*, 2> {
    if (first_estimates.empty()) return {nullptr, nullptr};
    return {first_estimates.at(host), first_estimates.at(target)};
  };
  if (form == BlockForm::kSquareRootBatch) {
    // A batch shares its pose blocks: one per (host, target) pose pair, its
    // members ordered by camera pair, so that those of one target view come
    // together (SquareRootBatch composes their Frame once).
    std::map<std::pair<int, int>, std::vector<const PhotometricBlock<N>*>> by_poses;
    for (const PhotometricBlock<N>& b : blocks) by_poses[{b.host_pose, b.target_pose}].push_back(&b);
    for (auto& [key, unordered] : by_poses) {
      const std::vector<const PhotometricBlock<N>*> members = OrderedByPair(unordered);
      double* host = poses.at(key.first);
      double* target = poses.at(key.second);
      if (host == nullptr) {
        std::vector<TrackingResidual<N>> residuals;
        residuals.reserve(members.size());
        for (const PhotometricBlock<N>* b : members) residuals.emplace_back(b->obs);
        owned->push_back(std::make_unique<SquareRootBatch<TrackingResidual<N>>>(std::move(residuals), loss));
        problem->AddResidualBlock(owned->back().get(), nullptr, target);
      } else {
        std::vector<BAResidual<N>> residuals;
        residuals.reserve(members.size());
        for (const PhotometricBlock<N>* b : members)
          residuals.emplace_back(b->obs, first_estimates_of(key.first, key.second));
        owned->push_back(std::make_unique<SquareRootBatch<BAResidual<N>>>(std::move(residuals), loss));
        problem->AddResidualBlock(owned->back().get(), nullptr, host, target);
      }
    }
    return;
  }
  const Differentiation differentiation =
      form == BlockForm::kAnalytic ? Differentiation::kAnalytic : Differentiation::kAutomatic;
  for (const PhotometricBlock<N>& b : blocks) {
    double* host = poses.at(b.host_pose);
    double* target = poses.at(b.target_pose);
    if (host == nullptr) {
      owned->push_back(MakeTrackingFactor<N>(b.obs, differentiation));
      problem->AddResidualBlock(owned->back().get(), loss, target);
    } else if (first_estimates.empty()) {
      owned->push_back(MakeBAFactor<N>(b.obs, differentiation));
      problem->AddResidualBlock(owned->back().get(), loss, host, target);
    } else {
      CHECK(differentiation == Differentiation::kAnalytic) << "first-estimate Jacobians need analytic derivatives";
      owned->push_back(std::make_unique<PhotometricBAFactor<N>>(b.obs, first_estimates_of(b.host_pose, b.target_pose)));
      problem->AddResidualBlock(owned->back().get(), loss, host, target);
    }
  }
}

}  // namespace pdlvo
