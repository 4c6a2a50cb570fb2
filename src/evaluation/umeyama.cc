#include "evaluation/umeyama.h"

#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/SVD>

#include "common/errors.h"

namespace pdlvo {
namespace {

Eigen::Matrix3Xd Positions(const Trajectory& trajectory) {
  Eigen::Matrix3Xd positions(3, trajectory.size());
  for (size_t i = 0; i < trajectory.size(); ++i) {
    positions.col(static_cast<Eigen::Index>(i)) = trajectory[i].T_w_b.translation();
  }
  return positions;
}

}  // namespace

UmeyamaResult UmeyamaAlignment(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y,
                               bool with_scale) {
  if (x.cols() != y.cols()) {
    throw std::invalid_argument("UmeyamaAlignment: point sets differ in size");
  }
  const Eigen::Index n = x.cols();
  if (n < 3) {
    throw InputError("Umeyama alignment needs at least 3 point pairs, got " +
                     std::to_string(n));
  }
  const Eigen::Vector3d mean_x = x.rowwise().mean();
  const Eigen::Vector3d mean_y = y.rowwise().mean();
  const Eigen::Matrix3Xd dx = x.colwise() - mean_x;
  const Eigen::Matrix3Xd dy = y.colwise() - mean_y;
  const double variance_x = dx.squaredNorm() / static_cast<double>(n);  // eq. 36
  const Eigen::Matrix3d covariance = dy * dx.transpose() / static_cast<double>(n);  // eq. 38

  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  // A copy: with a reference GCC 12 -O3 reports the SVD's values as maybe-uninitialized.
  const Eigen::Vector3d d = svd.singularValues();  // NOLINT(performance-unnecessary-copy-initialization)
  const int rank = (d.array() > std::numeric_limits<double>::epsilon()).count();
  if (rank < 2) {
    throw InputError("Umeyama alignment is degenerate: the points span less than a plane "
                     "(covariance rank " + std::to_string(rank) + ")");
  }
  // eq. 43: flip the smallest axis when U V^T would be a reflection.
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2) = -1.0;

  UmeyamaResult result;
  result.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();  // eq. 40
  result.scale = with_scale ? d.dot(s) / variance_x : 1.0;                        // eq. 42
  result.translation = mean_y - result.scale * result.rotation * mean_x;          // eq. 41
  return result;
}

UmeyamaResult AlignPositions(const Trajectory& ref, const Trajectory& est,
                             Alignment alignment) {
  if (ref.size() != est.size()) {
    throw std::invalid_argument("AlignPositions: trajectories differ in length");
  }
  if (alignment == Alignment::kNone) return UmeyamaResult();
  return UmeyamaAlignment(Positions(est), Positions(ref), alignment == Alignment::kSim3);
}

Trajectory TransformTrajectory(const Trajectory& trajectory, const UmeyamaResult& sim3) {
  Eigen::Isometry3d T_align = Eigen::Isometry3d::Identity();
  T_align.linear() = sim3.rotation;
  T_align.translation() = sim3.translation;
  Trajectory transformed = trajectory;
  for (StampedPose& pose : transformed) {
    pose.T_w_b.translation() *= sim3.scale;
    pose.T_w_b = T_align * pose.T_w_b;
  }
  return transformed;
}

}  // namespace pdlvo
