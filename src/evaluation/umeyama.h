#pragma once
// Least-squares similarity between two registered point sets (Umeyama, PAMI
// 1991), as evo's geometry.umeyama_alignment: find R, t, c minimising
// sum_i |y_i - (c R x_i + t)|^2, with c = 1 unless the scale is estimated.
#include <Eigen/Core>

#include "geometry/trajectory.h"

namespace pdlvo {

enum class Alignment { kNone, kSE3, kSim3 };

// y ~ scale * rotation * x + translation.
struct UmeyamaResult {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

// x and y hold one point per column. Throws InputError with fewer than 3
// points or when the covariance has rank < 2 (e.g. all points on a line),
// where the rotation is not determined; std::invalid_argument if the sizes
// differ.
UmeyamaResult UmeyamaAlignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y,
                               bool with_scale);

// Aligns the positions of `est` onto those of `ref` (same length, paired by
// index) with the given alignment; kNone returns the identity.
UmeyamaResult AlignPositions(const Trajectory& ref, const Trajectory& est,
                             Alignment alignment);

// Applies the similarity to every pose as evo does: the position is scaled
// first, then the pose is left-multiplied by [R|t]; orientations turn by R.
Trajectory TransformTrajectory(const Trajectory& trajectory, const UmeyamaResult& sim3);

}  // namespace pdlvo
