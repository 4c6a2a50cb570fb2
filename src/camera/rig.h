#pragma once
// A rig of N calibrated cameras plus a LiDAR, all relative to the body frame.
//
// N is a runtime value. Extrinsics are stored as T_cam_body (body -> camera,
// what projection needs) and T_body_lidar (LiDAR -> body, what scan
// transformation needs). rig.yaml (docs/design.md 5) stores T_body_cam for each
// camera and T_body_lidar, as 4x4 row-major lists of 16 numbers.
#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "camera/pinhole_camera.h"
#include "geometry/se3.h"

namespace pdlvo {

// The lens distortion of a camera's raw images. The rig's `intrinsics` are then
// the pinhole camera of the undistorted images (same size); readers remap every
// raw image into it once per frame (camera/undistortion.h).
struct LensDistortion {
  enum class Model {
    kRadtan,       // OpenCV's k1 k2 p1 p2 (Kalibr "radtan")
    kEquidistant,  // OpenCV's fisheye k1 k2 k3 k4 (Kalibr "equidistant")
  };
  Model model = Model::kRadtan;
  std::array<double, 4> coefficients{};
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // of the raw images
};

// "radtan", "equidistant"; anything else raises InputError naming `where`.
LensDistortion::Model ParseDistortionModel(const std::string& name, const std::string& where);
std::string DistortionModelName(LensDistortion::Model model);

struct RigCamera {
  std::string name;
  PinholeCamera intrinsics;  // of the (undistorted) images the pipeline sees
  std::optional<LensDistortion> distortion;
  Eigen::Isometry3d T_cam_body = Eigen::Isometry3d::Identity();
  // Optional validity mask (CV_8UC1, width x height, non-zero = valid); empty
  // means every pixel is valid. mask_file is the path as written in rig.yaml
  // (relative to the rig file's folder).
  cv::Mat mask;
  std::string mask_file;
  // The camera's image of a frame is taken at the frame's time plus this
  // (seconds): cameras triggered as a LiDAR sweeps past them have offsets of
  // tens of milliseconds; 0 for a synchronised rig.
  double time_offset_s = 0.0;
};

struct Rig {
  std::vector<RigCamera> cameras;
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  // Free text, e.g. what the body frame is; kept through read and write.
  std::string description;

  int num_cameras() const { return static_cast<int>(cameras.size()); }
};

// T_cam_body of every camera at its capture time, in a frame whose body moves
// with `twist_body` ([v; w] per second in the body frame, right perturbation:
// T_w_b(t + dt) = T_w_b(t) Exp(dt twist)): T_cam_body Exp(time_offset_s
// twist)^-1, so that p_cam = T * p_body maps a point of the body frame at the
// frame's time into the camera as it was when it took its image.
std::vector<Eigen::Isometry3d> CaptureExtrinsics(const Rig& rig, const Vector6d& twist_body);

// The middle of the cameras' capture times relative to the frame time (s):
// the mean of the earliest and the latest time_offset_s; 0 for a synchronised
// rig.
double CaptureMidpoint(const Rig& rig);

// The rig with its cameras' time offsets taken relative to `time` (s,
// relative to the frame time) instead: time_offset_s - time each.
Rig WithTimeOffsetsFrom(const Rig& rig, double time);

// The body estimated at `estimation_time` (s, relative to the frame time) ->
// the body at the frame time, along `twist_body`: T_w_b(frame time) =
// T_w_b(estimation time) x this = Exp(-estimation_time twist).
Eigen::Isometry3d EstimatedToFrameTime(double estimation_time, const Vector6d& twist_body);

// Reads rig.yaml; masks are loaded from files relative to its folder. Raises
// InputError on a missing file, unknown key, non-finite number, non-rigid
// transform, non-positive size or focal length, or a mask of the wrong size.
// A camera's optional `distortion` map holds `model` (radtan | equidistant),
// `coefficients` (4 numbers) and the raw images' `fx fy cx cy`.
Rig ReadRigYaml(const std::string& path);

// The same from the text of a rig file held in memory: `path` only names it in
// error messages, masks are loaded relative to `folder`.
Rig ParseRigYaml(const std::string& text, const std::string& path, const std::string& folder);

// Writes rig.yaml with full double precision (masks are referenced, not copied).
void WriteRigYaml(const Rig& rig, const std::string& path);

// A 4x4 row-major list as a rigid transform. Raises InputError (naming `where`)
// unless the last row is [0 0 0 1] and the rotation is orthonormal to 1e-5;
// the rotation is re-orthonormalised.
Eigen::Isometry3d RigidTransformFromRowMajor(const std::vector<double>& m, const std::string& where);

}  // namespace pdlvo
