#pragma once
// Sliding-window bundle adjustment over keyframe body poses with same-camera
// photometric residuals (paper Eq. 6-8) and a marginalisation prior
// (docs/design.md 4.4).
//
// Residuals: for every ordered pair (s, l), s != l, every point hosted in
// keyframe s camera j that projects into keyframe l camera j (inside, in
// front, not an outlier, not saturated) adds a BA factor over (T_w_bs, T_w_bl).
// Brightness (a, b) per (s, l, j) is re-estimated between solves. Selection,
// brightness, outliers, masks and capture times: problems/photometric_blocks.h.
//
// Gauge: the oldest keyframe of the window is held constant. Photometric
// residuals and the priors made from them constrain only relative poses (H
// keeps a 6-DoF null space, which the prior keeps too), so something must fix
// the gauge; holding the oldest keyframe is exact for that null space and
// keeps the trajectory anchored where it already is.
#include <Eigen/Core>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "camera/depth_point.h"
#include "camera/rig.h"
#include "factors/marginalization_prior.h"
#include "image/image_pyramid.h"
#include "problems/brightness.h"
#include "problems/photometric_blocks.h"

namespace pdlvo {

struct WindowKeyframe {
  int id = 0;
  Eigen::Matrix<double, 7, 1> T_w_b;  // pose storage [t, q], the optimised block
  std::vector<ImagePyramid> pyramids;  // per camera
  std::vector<DepthPoint> points;      // hosted here, with LiDAR depth (each camera at its capture time)
  // The body's motion at the keyframe ([v; w] per second, body frame), which
  // places cameras with a time offset at their capture time; held fixed.
  Vector6d twist = Vector6d::Zero();
};

struct WindowBAOptions {
  std::string loss = "huber";
  double loss_scale = 9.0;
  // c of DSO's gradient-dependent weight c^2 / (c^2 + |grad|^2) on each
  // pattern pixel's squared residual, from the host image's gradient at the
  // level in use (GradientWeight), at every level (the window starts from
  // tracked poses); 0: unweighted. DSO's 50.
  double gradient_weight = 50.0;
  int max_levels = 3;           // coarse to fine from this level down to 0
  int iterations_per_level = 10;
  int reselections = 2;
  double outlier_rms = 30.0;
  double saturation = 250.0;
  double relative_eigenvalue_threshold = 1e-8;  // of the marginalisation prior
  // Which keyframe leaves (KeyframeToMarginalize): one whose points are less
  // than this fraction visible in the newest keyframe.
  double marginalize_min_overlap = 0.05;
  // One Ceres block per keyframe pair holding the square root of its
  // Gauss-Newton system (factors/square_root_batch.h): the same cost,
  // gradient and steps. false: one Ceres block per observation.
  bool square_root_batch = true;
  bool analytic = true;  // false: one block per observation with automatic derivatives (reference)
  // "estimated": (a, b) per (host, target, camera) from the blocks, starting
  // from the previous estimate; "fixed": (1, 0), the ablation.
  std::string brightness = "estimated";
  // "all": each block's pattern is warped into the target keyframe by the
  // local map of the host patch at its depth (PatternWarp), so that a patch
  // that grows as the rig moves towards it is compared with what it became;
  // "none": the pattern's pixels shifted unchanged, as DSO does.
  std::string pattern_warp = "all";
  // First-estimate Jacobians: the keyframes the marginalisation prior ties
  // take the geometric part of their photometric Jacobians at the prior's
  // linearisation point x0, and the prior's Jacobian stays J0 (BAResidual,
  // MarginalizationPrior), so that residuals and prior keep one gauge however
  // far the BA moves them. Analytic derivatives only.
  bool first_estimate_jacobians = false;
  // Threads Ceres evaluates the window's residual blocks on. 1 repeats bit for
  // bit; more sum the cost in an order that depends on timing, so runs may
  // part in the last digits and then further.
  int num_threads = 1;
};

struct WindowBAStats {
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;
  int residuals = 0;
  double build_ms = 0.0, solve_ms = 0.0;
  std::map<std::pair<int, int>, int> pair_residuals;  // (host id, target id) -> blocks, finest level
};

class WindowBA {
 public:
  WindowBA(const Rig& rig, const WindowBAOptions& options);

  void AddKeyframe(WindowKeyframe keyframe);
  const std::vector<WindowKeyframe>& keyframes() const { return keyframes_; }
  WindowKeyframe* keyframe(int id);
  const MarginalizationPrior* prior() const { return prior_.get(); }

  WindowBAStats Optimize();

  // DSO's rule for which keyframe leaves (Engel et al., DSO, section 3.3):
  // the newest two always stay; of the others, the oldest whose points are
  // less than marginalize_min_overlap visible in the newest keyframe;
  // otherwise the one with the largest distance score
  //   sqrt(d(i, newest)) * sum_j 1 / (d(i, j) + eps),  j not i, not the newest two,
  // d the distance between keyframe positions, so that the window stays
  // spread out in space with a dense cluster near the newest. Needs at least
  // three keyframes.
  int KeyframeToMarginalize() const;

  // Fraction of keyframe `index`'s points (window order) that project inside
  // the same camera's image of the newest keyframe at the current estimate.
  double OverlapWithNewest(int index) const;

  // Linearises every residual touching keyframe `id` and the prior at the
  // current estimate (robust weights included), Schur-complements `id` out,
  // replaces the prior, and removes the keyframe and its points.
  // Returns the time it took (ms).
  double Marginalize(int id);

  // The Gauss-Newton system (H, g in tangent coordinates of every window
  // keyframe, in window order) of all current residuals and the prior at the
  // current estimate, with the residual selection of the finest level. For
  // tests of the prior.
  void Linearize(Eigen::MatrixXd* H, Eigen::VectorXd* g) const { Linearize(-1, H, g); }

 private:
  // As above; with touching >= 0 (a window index) only the residuals that
  // touch that keyframe, plus the prior.
  void Linearize(int touching, Eigen::MatrixXd* H, Eigen::VectorXd* g) const;

  // Brightness per (host id, target id, camera).
  using BrightnessMap = std::map<std::tuple<int, int, int>, Brightness>;

  // Per window index, the pose its BA Jacobians are taken at (the prior's x0
  // of the keyframes it ties) or null (the current estimate); empty without
  // first-estimate Jacobians. Points into the prior.
  std::vector<const double*> FirstEstimates() const;

  // Every window keyframe's views at `level` ([window index][camera]).
  std::vector<std::vector<CameraView>> ViewsAt(int level) const;

  // The blocks at the current estimate: every point of keyframe s camera j in
  // the same camera of every other keyframe l; with touching >= 0 only those
  // whose host or target is that window index (at level 0 a block's
  // selection does not depend on the others, so this is a subset of the full
  // one). With estimate_brightness the brightness is re-estimated into
  // *brightness_map, otherwise used as it is. The blocks point into `views`,
  // which must outlive them.
  std::vector<PhotometricBlock<8>> Select(const std::vector<std::vector<CameraView>>& views, int level, int touching,
                                          bool estimate_brightness, BrightnessMap* brightness_map) const;

  Rig rig_;
  WindowBAOptions options_;
  BlockForm form_;
  std::vector<std::vector<cv::Mat1b>> masks_;  // [camera][level]
  BlockSelectionOptions selection_;
  std::vector<WindowKeyframe> keyframes_;
  std::unique_ptr<MarginalizationPrior> prior_;
  BrightnessMap brightness_;
};

}  // namespace pdlvo
