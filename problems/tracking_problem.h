#pragma once
// Direct tracking of the current frame against the newest keyframe over all
// camera pairs (paper Eq. 3-5): T_cur_kf from photometric residuals of the
// keyframe's points in every current camera where they land, coarse to fine
// over the image pyramids.
//
// Per level: the blocks are selected at the current estimate
// (problems/photometric_blocks.h: a point of keyframe camera j enters a
// block for current camera l when it projects inside l's image and mask, in
// front of it; the brightness (a, b) of each (j, l) pair is re-estimated from
// those blocks; outliers under it are left out), the one-pose Ceres problem
// is solved, and this repeats `reselections` times so points that moved into
// another camera follow.
//
// Cameras triggered at different times (RigCamera::time_offset_s): each
// camera of the keyframe and of the current frame is placed at its capture
// time along its frame's motion (`twist`, per second in the body frame, held
// fixed during the solve), so the estimate stays T_cur_kf between the body
// frames at the frames' own times.
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "camera/depth_point.h"
#include "camera/rig.h"
#include "image/image_pyramid.h"
#include "problems/brightness.h"
#include "problems/photometric_blocks.h"

namespace pdlvo {

struct TrackingOptions {
  bool cross_view = true;            // all N x N pairs; false: same camera only
  std::vector<int> cameras;          // cameras used (host and target); empty = all
  std::string loss = "huber";
  double loss_scale = 9.0;           // per pattern pixel, intensity units
  // c of DSO's gradient-dependent weight c^2 / (c^2 + |grad|^2) on each
  // pattern pixel's squared residual, from the host image's gradient at the
  // level in use (GradientWeight), at the refining levels below
  // single_selection_below; 0: unweighted. The coarser levels stay
  // unweighted: there the track still has to find its basin, and the strong
  // edges are what pull it in. Off by default: weighted, tracking gains on
  // the synthetic suite and loses on PandaSet at half size
  // (docs/measurements.md, "DSO's gradient weight").
  double gradient_weight = 0.0;
  int pattern_size = 8;              // 8 (DSO) or 1
  // Which blocks warp the pattern into the target image (PatternWarp,
  // factors/photometric_observation.h) instead of shifting it unchanged as
  // DSO does: "none", "cross_view" (pairs of two cameras, whose views of a
  // patch differ most), "all".
  std::string pattern_warp = "cross_view";
  int max_levels = 5;                // coarsest level used (pyramids permitting)
  int iterations_per_solve = 8;      // the coarsest level may take twice as many
  int reselections = 2;              // solves per level above single_selection_below
  // Levels below this one select the pairs once: they start from the
  // converged estimate of the coarser level, so points hardly change camera.
  int single_selection_below = 2;
  // Ceres' stopping rules per solve: relative cost decrease, and step size
  // relative to the pose's 7 parameters.
  double function_tolerance = 1e-4;
  double parameter_tolerance = 1e-7;
  // Level k uses every (2^k)-th point, at most coarse_stride apart: coarse
  // images need far fewer points to find the basin, and they cost as much.
  int max_coarse_stride = 8;
  double outlier_rms = 30.0;         // per-pixel RMS residual above which a block is left out
  double saturation = 250.0;         // blocks with a target pattern pixel at or above this are left out
  double max_rmse = 20.0;            // verdict: failure above this final RMSE
  int min_residuals = 60;            // verdict: failure with fewer blocks
  // Verdict: failure when fewer than this fraction of the finest level's
  // blocks end with a per-pixel RMS below 2 x loss_scale, and fewer than
  // this fraction of its same-camera blocks too (a wrong minimum leaves many
  // blocks far off while the RMSE may still look moderate). Either share
  // can be low at the right pose: cross-view blocks compare two cameras'
  // responses from two view angles, and on real images half of them may
  // stay above that (PandaSet, full size, 5 m/s: 50% against 69% of the
  // same-camera ones); in fast turns a camera sees little of what it saw
  // (fast_turns, half size, frame 45 against keyframe 40 from the ground
  // truth: 82% of all blocks, 64% of its 253 same-camera ones). Measured
  // over all blocks on synthetic sequences: wrong minima ended at 55-62%,
  // good tracks at 69-93% (a 1 m gap on campus_day at 69%); with the
  // cross-view patterns warped, one wrong minimum of a stress test ends at
  // 72% and passes (test_tracking_problem: PanoramaSurvivesABlindedFrontCamera),
  // so the inliers cannot part them.
  double min_inlier_fraction = 0.65;
  // Verdict: failure when the keyframe's points explain less than this
  // fraction of the variance of the target intensities (TrackingResult::
  // explained_variance). Noise, as from a camera in the dark, passes the RMSE
  // and inlier tests under a low brightness gain but explains nothing.
  // Measured (60 frames of each scenario at half size, all cameras): tracked
  // frames 0.69-0.93 except a few in fast_turns; all-dark frames -2.7.
  double min_explained_variance = 0.3;
  // "estimated": (a, b) per pair from the blocks, starting from the previous
  // estimate (SetBrightness); "fixed": (1, 0), the ablation.
  std::string brightness = "estimated";
  bool analytic = true;              // analytic (fast) or automatic (reference) derivatives
  // All blocks as one Ceres residual block holding the square root of their
  // Gauss-Newton system (factors/square_root_batch.h; analytic only): the
  // same cost, gradient and steps, without Ceres' work per residual row.
  // false: one Ceres block per observation, the loss applied by Ceres.
  bool square_root_batch = true;
  // The coarse levels' RMSE (TrackingLevelStats::rmse), which nothing
  // decides on: computing it samples every coarse block once more. Without
  // it the coarse levels' rmse is NaN; the finest level's figures, which the
  // verdict needs, are always computed.
  bool coarse_level_statistics = false;
};

struct TrackingLevelStats {
  int level = 0;
  int residuals = 0;
  double rmse = 0.0;  // NaN at a coarse level without TrackingOptions::coarse_level_statistics
  int iterations = 0;
  double time_ms = 0.0;
  // Where time_ms goes, summed over the level's selections: choosing the
  // blocks (projection, sampling, outliers), brightness, building the
  // problem, Ceres' evaluations of the residual block (cost, gradient and
  // Gauss-Newton system), Ceres' linear solves, the rest of Ceres' solve;
  // what remains of time_ms is the statistics after each solve.
  double select_ms = 0.0;
  double brightness_ms = 0.0;
  double build_ms = 0.0;
  double evaluate_ms = 0.0;
  double linear_solve_ms = 0.0;
  double solver_other_ms = 0.0;
};

struct TrackingResult {
  bool success = false;
  std::string failure;  // why not, when !success
  Eigen::Isometry3d T_cur_kf = Eigen::Isometry3d::Identity();
  double rmse = 0.0;    // per pattern pixel, at the finest level
  int residuals = 0;    // blocks at the finest level
  double inlier_fraction = 0.0;  // of those blocks, per-pixel RMS below 2 x loss_scale
  // The same of the blocks between a camera and itself (0 where there are
  // none).
  double same_camera_inlier_fraction = 0.0;
  // 1 - (sum of squared residuals) / (sum of squared deviations of the target
  // intensities from their pair's mean), finest level: how much of the
  // images the keyframe's points explain (about 0 for noise).
  double explained_variance = 0.0;
  int iterations = 0;
  double time_ms = 0.0;
  int guess = 0;        // which initial guess won
  std::vector<TrackingLevelStats> levels;  // coarse to fine
  Eigen::MatrixXi pair_residuals;          // [keyframe camera][current camera], finest level
  Eigen::MatrixXd pair_rmse;               // the same pairs: RMSE per pattern pixel (0 without blocks)
  Eigen::MatrixXd pair_inlier_fraction;    // the same pairs: the inlier fraction (0 without blocks)
  std::vector<std::vector<Brightness>> brightness;  // [keyframe camera][current camera]
};

class Tracker {
 public:
  Tracker(const Rig& rig, const TrackingOptions& options);

  // The keyframe: one pyramid per camera (an empty pyramid: camera missing),
  // its points (depths in each camera at its capture time) and its body's
  // motion (for the capture times). Precomputes the points' pattern
  // intensities per level; the brightness starts again from (1, 0).
  void SetKeyframe(const std::vector<ImagePyramid>& pyramids, const std::vector<DepthPoint>& points,
                   const Vector6d& twist = Vector6d::Zero());

  // Tracks `current` (one pyramid per camera, its body moving with `twist`)
  // from one initial guess.
  TrackingResult Track(const std::vector<ImagePyramid>& current, const Eigen::Isometry3d& initial,
                       const Vector6d& twist = Vector6d::Zero()) const;

  // DSO-style: tries the guesses in order and returns the first success whose
  // RMSE is at most `good_rmse`, else the success with the lowest RMSE, else
  // the last failure.
  TrackingResult TrackWithGuesses(const std::vector<ImagePyramid>& current,
                                  const std::vector<Eigen::Isometry3d>& guesses, double good_rmse,
                                  const Vector6d& twist = Vector6d::Zero()) const;

  // Brightness estimates to start from, [keyframe camera][current camera]
  // (those of the previous frame's track).
  void SetBrightness(const std::vector<std::vector<Brightness>>& brightness);

  int num_levels() const { return levels_; }

 private:
  // The keyframe points' host samples, level by level (empty where a point's
  // pattern leaves the host image or mask at that level), so that a level's
  // selection reads one array in order.
  template <int N>
  using HostSamples = std::vector<std::vector<std::optional<HostSample<N>>>>;  // [level][point]

  // The gradient weight's constant at `level` (TrackingOptions::gradient_weight
  // at the refining levels, 0 = unweighted above them).
  double GradientWeightAt(int level) const;

  template <int N>
  TrackingResult TrackImpl(const std::vector<ImagePyramid>& current, const Eigen::Isometry3d& initial,
                           const Vector6d& twist, const HostSamples<N>& hosts) const;

  Rig rig_;
  TrackingOptions options_;
  BlockSelectionOptions selection_;
  BlockForm form_;
  std::vector<int> cameras_;
  std::vector<std::vector<cv::Mat1b>> masks_;  // [camera][level]
  int levels_ = 1;
  std::vector<ImagePyramid> keyframe_pyramids_;
  std::vector<std::vector<CameraView>> keyframe_views_;  // [level][camera]
  HostSamples<8> hosts8_;
  HostSamples<1> hosts1_;
  std::vector<Brightness> brightness_;  // [keyframe camera * n + current camera]
};

// Initial guesses in DSO's spirit: the given motion prediction, zero motion,
// and the prediction with small rotations about each axis (+- angle_rad);
// exact repeats left out.
std::vector<Eigen::Isometry3d> TrackingGuesses(const Eigen::Isometry3d& prediction, double angle_rad = 0.035);
// The same around the constant-velocity prediction step * last (last: the
// previous frame's T_cur_kf, step: its motion since the frame before), then,
// as DSO tries them, half the step, twice the step and no step, for motion
// that slows down, speeds up or stops (a turn that ends within a frame);
// exact repeats left out.
std::vector<Eigen::Isometry3d> TrackingGuesses(const Eigen::Isometry3d& last, const Eigen::Isometry3d& step,
                                               double angle_rad = 0.035);

// Why a track with these figures (its finest level last in result.levels)
// failed the options' verdict, or "" when it passed.
std::string TrackingVerdict(const TrackingResult& result, const TrackingOptions& options);

}  // namespace pdlvo
