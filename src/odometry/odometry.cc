#include "odometry/odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "image/image_sampler.h"

namespace pdlvo {
namespace {

double Millis(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

// The points in the body frame at the frame time (the cameras at their
// capture times, T_cam_body), with the intensity of their host image.
std::vector<KeyframePoint> BodyPoints(const std::vector<DepthPoint>& points, const std::vector<ImageF>& images,
                                      const Rig& rig, const std::vector<Eigen::Isometry3d>& T_cam_body) {
  std::vector<KeyframePoint> out;
  out.reserve(points.size());
  for (const DepthPoint& point : points) {
    const RigCamera& camera = rig.cameras[point.camera];
    const Eigen::Vector3d p_b = T_cam_body[point.camera].inverse() * camera.intrinsics.Unproject(point.pixel, point.depth);
    const ImageSampler image(images[point.camera]);
    out.push_back({p_b.cast<float>(), static_cast<float>(image(point.pixel.x(), point.pixel.y()))});
  }
  return out;
}

}  // namespace

Odometry::Odometry(const Rig& rig, const OdometryOptions& options)
    : options_(options),
      estimation_time_(options.compensate_time_offsets ? CaptureMidpoint(rig) : 0.0),
      rig_(WithTimeOffsetsFrom(rig, estimation_time_)),
      tracker_(rig_, options.tracking),
      mapper_(rig_, options.ba, options.window_size, options.run_ba && options.mapping_thread) {}

Eigen::Isometry3d Odometry::EstimatedToFrameTime(const Vector6d& twist) const {
  return pdlvo::EstimatedToFrameTime(estimation_time_, CaptureTwist(twist));
}

Vector6d Odometry::MotionTo(const StampedPose& now) const {
  if (recent_poses_.empty()) return Vector6d::Zero();
  return TwistBetween(recent_poses_.front(), now);
}

bool Odometry::MotionShapesKeyframes(const Frame& frame) const {
  const bool offsets = options_.compensate_time_offsets &&
                       std::any_of(rig_.cameras.begin(), rig_.cameras.end(),
                                   [](const RigCamera& c) { return c.time_offset_s != 0.0; });
  return offsets || (options_.deskew_scans && frame.scan.has_time());
}

void Odometry::RemakeFirstKeyframe() {
  const FirstKeyframe first = std::move(*first_keyframe_);
  first_keyframe_.reset();
  // Nothing of it has left the odometry yet: it is the only keyframe.
  if (keyframes_.size() != 1 || keyframes_.back().index != first.frame.index) return;
  keyframes_.clear();
  earlier_scan_.reset();
  FrameResult ignored;
  const Eigen::Isometry3d T_cur_kf_last = T_cur_kf_last_;
  const Eigen::Isometry3d velocity = velocity_;
  const int frames_since_keyframe = frames_since_keyframe_;
  MakeKeyframe(first.frame, first.pyramids, Eigen::Isometry3d::Identity(), twist_, true, &ignored);
  T_cur_kf_last_ = T_cur_kf_last;
  velocity_ = velocity;
  frames_since_keyframe_ = frames_since_keyframe;
}

Vector6d Odometry::CaptureTwist(const Vector6d& twist) const {
  return options_.compensate_time_offsets ? twist : Vector6d::Zero();
}

LidarScan Odometry::KeyframeScan(const Frame& frame, const Eigen::Isometry3d& T_w_b, const Vector6d& twist,
                                  bool* borrowed) {
  *borrowed = false;
  if (frame.scan.size() > 0) {
    LidarScan scan = frame.scan;
    if (!options_.deskew_scans) scan.time.clear();  // every point as if measured at the frame time
    scan = DeskewScan(scan, LidarTwist(rig_, twist), estimation_time_);
    earlier_scan_ = EarlierScan{scan, frame.index, T_w_b};
    return scan;
  }
  if (!earlier_scan_) return LidarScan();
  *borrowed = true;
  const LidarScan& earlier = earlier_scan_->scan;
  // Its keyframe's latest estimate, where the window still holds it (the BA
  // may have moved it).
  const auto keyframe = std::find_if(keyframes_.rbegin(), keyframes_.rend(),
                                     [this](const Keyframe& k) { return k.index == earlier_scan_->index; });
  const Eigen::Isometry3d T_w_b_earlier = keyframe != keyframes_.rend()
                                              ? keyframe->T_w_b * keyframe->T_estimated_frame.inverse()
                                              : earlier_scan_->T_w_b;
  const Eigen::Isometry3f T_now_earlier =
      (rig_.T_body_lidar.inverse() * T_w_b.inverse() * T_w_b_earlier * rig_.T_body_lidar).cast<float>();
  LidarScan moved = earlier;
  for (auto& p : moved.points) {
    const Eigen::Vector3f q = T_now_earlier * Eigen::Vector3f(p.x, p.y, p.z);
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
  return moved;
}

bool Odometry::MakeKeyframe(const Frame& frame, const std::vector<ImagePyramid>& all_pyramids,
                            const Eigen::Isometry3d& T_w_b, const Vector6d& twist, bool restart_window,
                            FrameResult* result) {
  const auto start = std::chrono::steady_clock::now();
  // Cameras left out (options.tracking.cameras, or without a usable image)
  // give no points and no BA residuals, so the whole point budget goes to the
  // cameras in use.
  std::vector<ImageF> images = frame.images;
  std::vector<ImagePyramid> pyramids = all_pyramids;
  const std::vector<int> usable = UsableCameras(all_pyramids);
  for (int c = 0; c < rig_.num_cameras() && c < static_cast<int>(images.size()); ++c) {
    if (std::find(usable.begin(), usable.end(), c) != usable.end()) continue;
    images[c] = ImageF();
    pyramids[c] = ImagePyramid();
  }
  const Vector6d capture_twist = CaptureTwist(twist);
  const std::vector<Eigen::Isometry3d> extrinsics = CaptureExtrinsics(rig_, capture_twist);
  const LidarScan scan = KeyframeScan(frame, T_w_b, twist, &result->depth_from_earlier_scan);
  const auto projections = ProjectScan(scan, rig_, extrinsics, options_.projection);
  const std::vector<DepthPoint> points = SelectPoints(images, rig_, projections, options_.selection);
  result->frontend_ms = Millis(start);
  result->keyframe_points = static_cast<int>(points.size());
  if (result->keyframe_points < options_.min_keyframe_points) return false;
  const Eigen::Isometry3d T_estimated_frame = EstimatedToFrameTime(twist);
  std::vector<KeyframePoint> body_points = BodyPoints(points, images, rig_, extrinsics);
  const Eigen::Isometry3f T_frame_estimated = T_estimated_frame.inverse().cast<float>();
  for (KeyframePoint& p : body_points) p.p_b = T_frame_estimated * p.p_b;
  keyframes_.push_back({frame.index, frame.timestamp, T_w_b * T_estimated_frame, std::move(body_points),
                        T_estimated_frame});
  // Tracked against the newest keyframe so far: where the BA moves that one,
  // this one moves with it until the BA has refined it too.
  reference_id_ = restart_window ? -1 : keyframe_id_;
  T_reference_kf_ = T_w_kf_.inverse() * T_w_b;
  keyframe_id_ = frame.index;
  T_w_kf_ = T_w_b;
  if (options_.run_ba) {
    WindowKeyframe k;
    k.id = frame.index;
    k.T_w_b = PoseToVector(T_w_b);
    k.pyramids = pyramids;
    k.twist = capture_twist;
    // The window's share: every n-th point (the selection spreads them over the images).
    const int stride = std::max<int>(1, static_cast<int>(points.size()) / std::max(1, options_.ba_points_per_keyframe));
    for (std::size_t i = 0; i < points.size(); i += stride) k.points.push_back(points[i]);
    keyframes_in_mapping_.push_back(frame.index);
    newest_refined_ = false;
    mapper_.Submit(std::move(k), restart_window, reference_id_, T_reference_kf_);
    // Inline, the window is refined already: the keyframe starts at its refined pose.
    if (!options_.mapping_thread) TakeMappingUpdate(result);
  }
  tracker_.SetKeyframe(pyramids, points, capture_twist);
  keyframe_points_ = points;
  T_cur_kf_last_ = Eigen::Isometry3d::Identity();
  frames_since_keyframe_ = 0;
  result->T_w_b = T_w_kf_;
  result->keyframe = true;
  return true;
}

FrameResult Odometry::Process(const Frame& frame) {
  FrameResult result = ProcessFrame(frame);
  const Eigen::Isometry3d T_estimated_frame = EstimatedToFrameTime(twist_);
  QueueFirstPose();
  if (first_keyframe_)
    first_pose_ = StampedPose{result.timestamp, result.T_w_b};
  else
    QueuePose(result, T_estimated_frame);
  result.T_w_b = result.T_w_b * T_estimated_frame;
  return result;
}

void Odometry::QueueFirstPose() {
  if (!first_pose_) return;
  queued_poses_.push_back({first_pose_->t, keyframe_id_, Eigen::Isometry3d::Identity(),
                           first_pose_->T_w_b * EstimatedToFrameTime(twist_)});
  first_pose_.reset();
}

void Odometry::QueuePose(const FrameResult& result, const Eigen::Isometry3d& T_estimated_frame) {
  const Eigen::Isometry3d T_w_b = result.T_w_b * T_estimated_frame;
  if (newest_refined_ || keyframe_id_ < 0)
    queued_poses_.push_back({result.timestamp, keyframe_id_, Eigen::Isometry3d::Identity(), T_w_b});
  else
    queued_poses_.push_back({result.timestamp, keyframe_id_, T_w_kf_.inverse() * T_w_b, std::nullopt});
}

std::vector<StampedPose> Odometry::TakeFinalPoses() {
  std::vector<StampedPose> final_poses;
  while (!queued_poses_.empty() && queued_poses_.front().T_w_b) {
    final_poses.push_back({queued_poses_.front().t, *queued_poses_.front().T_w_b});
    queued_poses_.pop_front();
  }
  return final_poses;
}

FrameResult Odometry::ProcessFrame(const Frame& frame) {
  FrameResult result;
  result.index = frame.index;
  result.timestamp = frame.timestamp;
  TakeMappingUpdate(&result);
  std::vector<ImagePyramid> pyramids = BuildPyramids(frame.images, options_.pyramid);
  for (int c = 0; c < static_cast<int>(pyramids.size()); ++c) {
    const ImagePyramid& p = pyramids[c];
    // The coarsest level has the image's mean at a fraction of the cost.
    if (p.num_levels() == 0 || cv::mean(p.level(p.num_levels() - 1))[0] >= options_.min_image_mean) continue;
    pyramids[c] = ImagePyramid();
    result.dark_cameras.push_back(c);
  }
  if (keyframe_id_ < 0) {
    // Until a frame has depth enough for the first keyframe, the frames stay
    // at the origin, untracked; the first keyframe defines it. Its motion is
    // not known yet: where it matters (cameras triggered at other times,
    // scans to deskew) the keyframe is made again once the next frame has
    // been tracked.
    result.tracked = MakeKeyframe(frame, pyramids, Eigen::Isometry3d::Identity(), Vector6d::Zero(), false, &result);
    if (result.tracked) {
      if (MotionShapesKeyframes(frame)) first_keyframe_ = FirstKeyframe{frame, pyramids};
      recent_poses_.push_back({frame.timestamp, Eigen::Isometry3d::Identity()});
    }
    return result;
  }
  // Constant velocity: the last step's motion again.
  const Eigen::Isometry3d prediction = velocity_ * T_cur_kf_last_;
  const auto start = std::chrono::steady_clock::now();
  const double good_rmse = last_rmse_ > 0.0 ? options_.good_rmse_factor * last_rmse_ : options_.good_rmse;
  result.tracking =
      tracker_.TrackWithGuesses(pyramids, TrackingGuesses(T_cur_kf_last_, velocity_), good_rmse, CaptureTwist(twist_));
  result.track_ms = Millis(start);
  result.tracked = result.tracking.success;
  if (result.tracked) {
    last_rmse_ = result.tracking.rmse;
    tracker_.SetBrightness(result.tracking.brightness);
  }
  Eigen::Isometry3d T_cur_kf = result.tracked ? result.tracking.T_cur_kf : prediction;
  velocity_ = T_cur_kf * T_cur_kf_last_.inverse();
  twist_ = MotionTo({frame.timestamp, T_w_kf_ * T_cur_kf.inverse()});
  if (first_keyframe_ && result.tracked && first_keyframe_->frame.index == keyframe_id_) {
    // The first keyframe again, its cameras and scan now placed along the
    // motion just measured, and this frame tracked against it again.
    RemakeFirstKeyframe();
    const TrackingResult again = tracker_.TrackWithGuesses(pyramids, TrackingGuesses(T_cur_kf), good_rmse,
                                                           CaptureTwist(twist_));
    result.track_ms = Millis(start);
    if (again.success) {
      result.tracking = again;
      last_rmse_ = again.rmse;
      tracker_.SetBrightness(again.brightness);
      T_cur_kf = again.T_cur_kf;
      velocity_ = T_cur_kf * T_cur_kf_last_.inverse();
      twist_ = MotionTo({frame.timestamp, T_w_kf_ * T_cur_kf.inverse()});
    }
  }
  first_keyframe_.reset();
  recent_poses_.push_back({frame.timestamp, T_w_kf_ * T_cur_kf.inverse()});
  while (recent_poses_.size() > kTwistSteps) recent_poses_.pop_front();
  T_cur_kf_last_ = T_cur_kf;
  ++frames_since_keyframe_;
  const Eigen::Isometry3d T_w_b = T_w_kf_ * T_cur_kf.inverse();
  result.T_w_b = T_w_b;
  if (!result.tracked) {
    // Lost: a fresh keyframe from this frame's LiDAR at the predicted pose,
    // starting a new window (its oldest keyframe holds the gauge there).
    const Eigen::Isometry3d velocity = velocity_;
    MakeKeyframe(frame, pyramids, T_w_b, twist_, true, &result);
    velocity_ = velocity;
    return result;
  }
  // Visibility counts the cameras this frame can use (not dark, not missing).
  const KeyframeCues cues =
      MeasureKeyframeCues(rig_, keyframe_points_, T_cur_kf, options_.tracking.cross_view, UsableCameras(pyramids),
                          result.tracking.brightness, result.tracking.pair_residuals);
  result.cues = cues;
  if (NeedsKeyframe(cues, result.tracking.inlier_fraction, frames_since_keyframe_, options_.keyframe)) {
    const Eigen::Isometry3d velocity = velocity_;
    MakeKeyframe(frame, pyramids, T_w_b, twist_, false, &result);
    velocity_ = velocity;
  }
  return result;
}

std::vector<int> Odometry::UsableCameras(const std::vector<ImagePyramid>& pyramids) const {
  const auto& listed = options_.tracking.cameras;
  std::vector<int> usable;
  for (int c = 0; c < rig_.num_cameras() && c < static_cast<int>(pyramids.size()); ++c) {
    if (pyramids[c].num_levels() > 0 && (listed.empty() || std::find(listed.begin(), listed.end(), c) != listed.end()))
      usable.push_back(c);
  }
  return usable;
}

std::vector<Keyframe> Odometry::TakeFinishedKeyframes() {
  const auto held = [this](const Keyframe& k) {
    const auto in = [&k](const auto& ids) { return std::find(ids.begin(), ids.end(), k.index) != ids.end(); };
    return in(window_ids_) || in(keyframes_in_mapping_);
  };
  std::vector<Keyframe> finished, kept;
  for (Keyframe& k : keyframes_) (held(k) ? kept : finished).push_back(std::move(k));
  keyframes_ = std::move(kept);
  return finished;
}

void Odometry::FinishMapping() {
  mapper_.WaitUntilIdle();
  FrameResult ignored;
  TakeMappingUpdate(&ignored);
  QueueFirstPose();
}

void Odometry::TakeMappingUpdate(FrameResult* result) {
  MappingUpdate update = mapper_.TakeUpdate();
  if (update.keyframes_done == 0) return;
  keyframes_in_mapping_.erase(keyframes_in_mapping_.begin(), keyframes_in_mapping_.begin() + update.keyframes_done);
  window_ids_ = std::move(update.window_ids);
  for (double ms : update.ba_ms) result->ba_ms += ms;
  const Eigen::Isometry3d T_w_kf_before = T_w_kf_;
  if (const auto newest = update.poses.find(keyframe_id_); newest != update.poses.end()) {
    T_w_kf_ = newest->second;
    reference_id_ = -1;
    newest_refined_ = true;
  } else if (const auto reference = update.poses.find(reference_id_); reference != update.poses.end()) {
    T_w_kf_ = reference->second * T_reference_kf_;
  }
  // The recent frames move with their keyframe, so that the motion estimated
  // over them (twist_) is the body's and not the BA's correction.
  const Eigen::Isometry3d correction = T_w_kf_ * T_w_kf_before.inverse();
  for (StampedPose& recent : recent_poses_) recent.T_w_b = correction * recent.T_w_b;
  for (QueuedPose& queued : queued_poses_) {
    const auto refined = update.poses.find(queued.kf_id);
    if (!queued.T_w_b && refined != update.poses.end()) queued.T_w_b = refined->second * queued.T_kf_b;
  }
  for (const auto& [id, pose] : update.poses) {
    // The window holds the newest keyframes, so search from the back.
    for (auto it = keyframes_.rbegin(); it != keyframes_.rend(); ++it) {
      if (it->index != id) continue;
      it->T_w_b = pose * it->T_estimated_frame;
      break;
    }
  }
}

}  // namespace pdlvo
