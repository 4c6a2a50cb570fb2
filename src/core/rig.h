#pragma once
// A rig of N calibrated cameras plus a LiDAR, all relative to the body frame.
//
// N is a runtime value. Extrinsics are stored as T_cam_body (body -> camera,
// what projection needs) and T_body_lidar (LiDAR -> body, what scan
// transformation needs). rig.yaml (DESIGN.md 5.1) stores T_body_cam for each
// camera and T_body_lidar, as 4x4 row-major lists of 16 numbers.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "core/pinhole_camera.h"
#include "core/se3.h"

namespace pdlvo {

struct RigCamera {
  std::string name;
  PinholeCamera intrinsics;
  Eigen::Isometry3d T_cam_body = Eigen::Isometry3d::Identity();
  // Optional validity mask (CV_8UC1, width x height, non-zero = valid); empty
  // means every pixel is valid. mask_file is the path as written in rig.yaml
  // (relative to the rig file's folder).
  cv::Mat mask;
  std::string mask_file;
};

struct Rig {
  std::vector<RigCamera> cameras;
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  // Free text, e.g. what the body frame is; kept through read and write.
  std::string description;

  int num_cameras() const { return static_cast<int>(cameras.size()); }
};

// Reads rig.yaml; masks are loaded from files relative to its folder. Raises
// InputError on a missing file, unknown key, non-finite number, non-rigid
// transform, non-positive size or focal length, or a mask of the wrong size.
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
