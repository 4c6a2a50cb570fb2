#pragma once
// Importer for the "ncamera" YAML calibration format of ethz-asl (used, e.g.,
// for the NCLT Ladybug3 in ../shared/data/calibration/): a list of pinhole
// cameras with `intrinsics` [fx, fy, cx, cy] and `T_B_C` (camera -> body, 4x4
// row-major).
#include <string>
#include <vector>

#include "camera/rig.h"

namespace pdlvo {

struct NCameraImportOptions {
  // Indices into the file's camera list, in the order they take in the rig;
  // empty = all.
  std::vector<int> camera_indices;
  // Rig camera names are name_prefix + file index ("cam1", ...).
  std::string name_prefix = "cam";
  // The LiDAR extrinsic to put in the rig (the ncamera file has none).
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  std::string description;
};

// Raises InputError on a missing file, a camera type other than pinhole, a
// non-zero distortion, a bad index or malformed matrices.
Rig ImportNCameraYaml(const std::string& path, const NCameraImportOptions& options);

}  // namespace pdlvo
