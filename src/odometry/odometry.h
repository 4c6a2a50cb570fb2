#pragma once
// The odometry pipeline (docs/design.md 1): per frame, track against the newest
// keyframe over all camera pairs from a constant-velocity prediction; make a
// keyframe when the view changed enough (LiDAR depth for its points), refine
// the window of keyframes by bundle adjustment, marginalise the oldest, and
// output T_w_body of every frame (w = body frame of the first frame).
// Frames with missing images or scans go through: what is there is used.
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "camera/rig.h"
#include "geometry/trajectory.h"
#include "image/image_pyramid.h"
#include "io/frame.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "odometry/keyframe_decision.h"
#include "odometry/mapper.h"
#include "problems/tracking_problem.h"

namespace pdlvo {

struct OdometryOptions {
  TrackingOptions tracking;
  WindowBAOptions ba;
  ProjectionOptions projection;
  SelectionOptions selection;   // points per keyframe for tracking
  int ba_points_per_keyframe = 250;  // the window keeps about window_size x this (DSO: 1500)
  PyramidOptions pyramid;
  int window_size = 6;
  bool run_ba = true;
  // The window BA on a thread of its own beside tracking (Mapper): a keyframe
  // is output at its tracked pose, and later frames follow the refined pose
  // once the BA has finished. false: the BA finishes before Process returns,
  // and a run repeats bit for bit.
  bool mapping_thread = false;
  KeyframeCriteria keyframe;
  // A frame becomes a keyframe only with at least this many points with depth
  // (an empty scan, all cameras dark): otherwise the newest keyframe stays and
  // the next frame tries again.
  int min_keyframe_points = 100;
  // A camera whose image has a mean intensity below this (0..255) is in the
  // dark (a lens cap, a tunnel, a failed exposure) and is left out of the
  // frame as if it had no image: its noise would pass for texture. Measured:
  // an all-dark synthetic camera 8.5, the scenarios' images 110-145.
  double min_image_mean = 20.0;
  // Accept the first guess that tracks with an RMSE of at most good_rmse_factor
  // x the previous frame's (good_rmse before the first track); otherwise try
  // all guesses and keep the lowest RMSE. An absolute threshold fails both
  // ways: indoors (RMSE ~13) it sent good tracks to wrong minima of other
  // guesses, in fast turns the guesses are needed.
  double good_rmse = 12.0;
  double good_rmse_factor = 1.3;
  // Scans with per-point times are moved to the frame time along the
  // estimated motion (DeskewScan) before they give depth.
  bool deskew_scans = true;
  // Cameras with a time offset (RigCamera::time_offset_s) are placed where
  // they were when they took their image, along the frame's estimated
  // motion, in tracking, in the window BA and for their LiDAR depth, and the
  // body is estimated at the middle of the capture times (Odometry::
  // estimation_time_); false: as if every camera fired at the frame time
  // (the ablation).
  bool compensate_time_offsets = true;

  OdometryOptions() {
    // Keyframes arrive tracked: the finest level suffices, and a few
    // iterations per keyframe (the window keeps refining as it slides, as in
    // DSO). Measured (pdlvo_bench_ba, 7 keyframes from 0.1 deg / 1 cm): 5
    // iterations per selection end 3.2 mm / 0.014 deg off, 10 end 2.5 mm /
    // 0.011 deg in twice the time.
    ba.max_levels = 1;
    ba.iterations_per_level = 5;
  }
};

struct FrameResult {
  int index = 0;
  double timestamp = 0.0;
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();  // at the frame time
  bool tracked = false;   // false: the pose is the motion prediction
  bool keyframe = false;
  int keyframe_points = -1;  // points with depth a keyframe attempt found (-1: none tried)
  // The keyframe attempt had no scan of its own and took its depth from the
  // newest earlier scan, moved by the estimated motion.
  bool depth_from_earlier_scan = false;
  std::vector<int> dark_cameras;  // left out: mean intensity below min_image_mean
  TrackingResult tracking;
  // Of the tracked pose against the newest keyframe before this frame; none
  // for the first keyframe and for frames not tracked.
  std::optional<KeyframeCues> cues;
  // ba_ms: the window BA runs whose results this frame took up (with
  // mapping_thread, those that finished since the previous frame).
  double track_ms = 0.0, frontend_ms = 0.0, ba_ms = 0.0;
};

// A point a keyframe selected, for the map: its position in the keyframe's
// body frame (from the LiDAR depth) and the keyframe image's intensity there.
// Floats keep it at 16 bytes (about 32 KB for a keyframe's 2000 points).
struct KeyframePoint {
  Eigen::Vector3f p_b;
  float intensity;
};

struct Keyframe {
  int index;         // frame index
  double timestamp;
  Eigen::Isometry3d T_w_b;  // at the frame time: the window BA's latest estimate; final once marginalised
  std::vector<KeyframePoint> points;  // in the body frame at the frame time
  // The body at the odometry's estimation time -> at the frame time (along
  // the keyframe's motion): T_w_b = the estimate x this.
  Eigen::Isometry3d T_estimated_frame = Eigen::Isometry3d::Identity();
};

class Odometry {
 public:
  Odometry(const Rig& rig, const OdometryOptions& options);

  // Tracks the frame (and makes it a keyframe where it should be).
  // result.T_w_b is the pose as known now; TakeFinalPoses gives it once the
  // keyframe it was tracked against has been refined.
  FrameResult Process(const Frame& frame);

  // The frames' poses that are final, in frame order, each once: a frame's
  // pose is the refined pose of the keyframe it was tracked against (after
  // that keyframe's own window BA) x the tracked motion from it. Inline
  // mapping (or none) makes each frame's pose final as Process returns, and
  // equal to its result.T_w_b; with mapping_thread it follows once the BA
  // has finished.
  std::vector<StampedPose> TakeFinalPoses();

  // The keyframes not yet taken by TakeFinishedKeyframes, oldest first: those
  // in the window as the BA left them, and those that left it since.
  const std::vector<Keyframe>& Keyframes() const { return keyframes_; }

  // Hands over the keyframes whose pose is final (marginalised, or left in a
  // window that a lost track restarted; every keyframe without BA), oldest
  // first. A caller that takes them after every frame keeps the odometry's
  // memory to the window, however long the run.
  std::vector<Keyframe> TakeFinishedKeyframes();

  // Waits for the mapping of every keyframe made so far and takes up its
  // poses (with mapping_thread; otherwise nothing is pending). For the end of
  // a run: Keyframes() then holds the final estimates, and TakeFinalPoses
  // every frame's.
  void FinishMapping();

 private:
  FrameResult ProcessFrame(const Frame& frame);
  // Queues the frame's pose for TakeFinalPoses (result.T_w_b at the
  // estimation time, then T_estimated_frame to the frame time): final now,
  // or relative to the newest keyframe until the mapping has refined it.
  void QueuePose(const FrameResult& result, const Eigen::Isometry3d& T_estimated_frame);
  // Queues first_pose_, if any, at the frame time along the motion now known
  // (twist_).
  void QueueFirstPose();
  // The body at the estimation time -> at the frame time, along `twist`.
  Eigen::Isometry3d EstimatedToFrameTime(const Vector6d& twist) const;
  // False, changing nothing, when the frame has fewer than
  // options_.min_keyframe_points points with depth.
  // `twist` is the frame's motion (body, per second).
  bool MakeKeyframe(const Frame& frame, const std::vector<ImagePyramid>& pyramids, const Eigen::Isometry3d& T_w_b,
                    const Vector6d& twist, bool restart_window, FrameResult* result);
  // The constant motion from the oldest of recent_poses_ to `now`.
  Vector6d MotionTo(const StampedPose& now) const;
  // Whether a keyframe made of this frame depends on its motion (cameras
  // with time offsets to compensate, or a scan to deskew).
  bool MotionShapesKeyframes(const Frame& frame) const;
  // Makes the first keyframe again with the motion now estimated (twist_).
  void RemakeFirstKeyframe();
  // The motion that places the cameras at their capture times: `twist`, or
  // zero without compensation.
  Vector6d CaptureTwist(const Vector6d& twist) const;
  // The scan that gives the keyframe its depth, in the LiDAR frame at the
  // estimation time: the frame's own, deskewed; without one, the newest
  // keyframe's scan moved by the estimated motion (*borrowed set); else empty.
  LidarScan KeyframeScan(const Frame& frame, const Eigen::Isometry3d& T_w_b, const Vector6d& twist, bool* borrowed);
  // The cameras in use (options_.tracking.cameras) with an image in this frame.
  std::vector<int> UsableCameras(const std::vector<ImagePyramid>& pyramids) const;
  // Takes up what the mapping finished: the window's poses into keyframes_
  // (and T_w_kf_ for the newest keyframe), its time into result->ba_ms.
  void TakeMappingUpdate(FrameResult* result);

  OdometryOptions options_;
  // The time, relative to the frame time, the body pose is estimated at: the
  // middle of the cameras' capture times (CaptureMidpoint) where time offsets
  // are compensated, else 0. A motion estimated with an error places each
  // camera off by that error times the camera's time from the body's, so
  // the body is estimated where the longest of those times is shortest
  // (on PandaSet 41 ms instead of 100 ms); poses go out at the frame time.
  double estimation_time_;
  Rig rig_;  // the time offsets from estimation_time_
  Tracker tracker_;
  Mapper mapper_;
  std::deque<int> keyframes_in_mapping_;  // submitted to mapper_, not yet processed, oldest first
  std::vector<int> window_ids_;           // the mapper's window as last taken up
  // The keyframe the newest was tracked against (-1: none, or the mapping
  // has refined the newest already), and the newest's pose relative to it.
  int reference_id_ = -1;
  Eigen::Isometry3d T_reference_kf_ = Eigen::Isometry3d::Identity();
  bool newest_refined_ = true;  // the mapping has refined the newest keyframe (or there is none to refine)
  // Frames' poses for TakeFinalPoses, in frame order: final (T_w_b set), or
  // T_kf_b relative to keyframe kf_id until the mapping refines it.
  struct QueuedPose {
    double t;
    int kf_id;
    Eigen::Isometry3d T_kf_b;  // the body at the frame time, the keyframe at the estimation time
    std::optional<Eigen::Isometry3d> T_w_b;
  };
  std::deque<QueuedPose> queued_poses_;
  int keyframe_id_ = -1;                 // frame index of the newest keyframe
  Eigen::Isometry3d T_w_kf_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_cur_kf_last_ = Eigen::Isometry3d::Identity();  // of the previous frame
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();       // T_cur_prev of the previous step
  // The body's motion (body frame, per second, T_w_b(t + dt) = T_w_b(t)
  // Exp(dt twist)) over the last kTwistSteps frame steps: the capture times
  // and the deskew follow it. Over one step the tracking noise, divided by
  // 0.1 s, moved cameras by centimetres; over two it halves.
  static constexpr std::size_t kTwistSteps = 2;
  Vector6d twist_ = Vector6d::Zero();
  std::deque<StampedPose> recent_poses_;  // the last kTwistSteps frames' T_w_b, oldest first
  // The newest keyframe's scan, deskewed (LiDAR frame at its time), with the
  // keyframe's frame index and pose: depth for a keyframe whose frame lost
  // its scan.
  struct EarlierScan {
    LidarScan scan;
    int index;
    Eigen::Isometry3d T_w_b;
  };
  std::optional<EarlierScan> earlier_scan_;
  // The first keyframe's frame, until the frame after it is tracked, when its
  // motion shapes it (MotionShapesKeyframes).
  struct FirstKeyframe {
    Frame frame;
    std::vector<ImagePyramid> pyramids;
  };
  std::optional<FirstKeyframe> first_keyframe_;
  // Its frame's pose at the estimation time, queued for TakeFinalPoses once
  // the motion that takes it to the frame time is known (with the next frame).
  std::optional<StampedPose> first_pose_;
  std::vector<DepthPoint> keyframe_points_;  // the newest keyframe's, for its cues
  int frames_since_keyframe_ = 0;
  double last_rmse_ = 0.0;  // of the previous successful track
  std::vector<Keyframe> keyframes_;
};

}  // namespace pdlvo
