#pragma once
// Importer for Kalibr's camchain.yaml (the camera-chain calibration written by
// kalibr_calibrate_cameras): entries cam0, cam1, ... with camera_model
// pinhole, intrinsics [fu, fv, pu, pv], distortion_model radtan | equidistant
// | none, distortion_coeffs (4), resolution [width, height] and, for cam n > 0,
// T_cn_cnm1 (4x4, maps points of camera n-1 into camera n). Kalibr's other keys
// (T_cam_imu, cam_overlaps, rostopic, timeshift_cam_imu) are accepted and not used.
//
// The rig's cameras get the undistorted pinhole intrinsics of UndistortedPinhole
// (undistortion.h: every pixel has a raw source) and keep the distortion, so
// that readers undistort the raw images.
#include <string>

#include "camera/rig.h"

namespace pdlvo {

struct KalibrImportOptions {
  // The body frame: T_body_cam0 (identity: the body is cam0).
  Eigen::Isometry3d T_body_cam0 = Eigen::Isometry3d::Identity();
  // The LiDAR extrinsic relative to cam0 (Kalibr has none).
  Eigen::Isometry3d T_cam0_lidar = Eigen::Isometry3d::Identity();
  std::string description;
};

// Rig cameras are named as in the file (cam0, cam1, ...). Raises InputError
// naming the file and the key on a missing or unknown key, a camera model other
// than pinhole, an unsupported distortion model, a gap in the cam<n> numbering
// or a transform that is not rigid.
Rig ImportKalibrCamchain(const std::string& path, const KalibrImportOptions& options);

}  // namespace pdlvo
