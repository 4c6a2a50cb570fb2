#pragma once
// NCLT ground truth: groundtruth_<date>.csv, one row "utime,x,y,z,roll,pitch,yaw"
// (microseconds; metres and radians, SSC: R = Rz(yaw) Ry(pitch) Rx(roll)): the
// pose of the NCLT body frame in a local frame, at the rate of NCLT's SLAM
// solution (not at the camera times).
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pdlvo {

struct NcltPose {
  std::int64_t utime = 0;
  Eigen::Isometry3d T_local_body = Eigen::Isometry3d::Identity();
};

// Rows with a non-finite number are skipped and counted in *skipped_rows (the
// real files have a few). Raises InputError naming the file and line on a
// malformed row or a utime that does not increase, and when no row is left.
std::vector<NcltPose> ReadNcltGroundTruth(const std::string& path, int* skipped_rows);

// The pose at `utime`: the translation interpolated linearly and the rotation
// by slerp between the two rows around it (a row's own pose at its utime);
// nothing outside the rows' span.
std::optional<Eigen::Isometry3d> InterpolateNcltPose(const std::vector<NcltPose>& poses, std::int64_t utime);

}  // namespace pdlvo
