#include "factors/marginalization_prior.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "geometry/pose_manifold.h"
#include "geometry/se3.h"

namespace pdlvo {

std::unique_ptr<MarginalizationPrior> MarginalizationPrior::FromInformation(
    const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const std::vector<int>& keyframe_ids,
    const std::vector<Pose>& linearization_points, double relative_eigenvalue_threshold,
    bool first_estimate_jacobian) {
  const int n = static_cast<int>(keyframe_ids.size());
  if (n == 0 || static_cast<int>(linearization_points.size()) != n || H.rows() != 6 * n || H.cols() != 6 * n ||
      g.size() != 6 * n)
    throw InputError("marginalization prior: H must be 6n x 6n and g 6n for n = " + std::to_string(n) + " blocks");
  if (!H.allFinite() || !g.allFinite()) throw InputError("marginalization prior: H or g is not finite");
  for (const Pose& x0 : linearization_points) {
    if (!x0.allFinite() || std::abs(x0.tail<4>().norm() - 1.0) > 1e-6)
      throw InputError("marginalization prior: a linearisation point is not a finite pose with a unit quaternion");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (H + H.transpose()));
  const Eigen::VectorXd& s = eigen.eigenvalues();  // ascending
  const double threshold = relative_eigenvalue_threshold * std::max(s[s.size() - 1], 0.0);
  std::vector<int> kept;
  for (int i = 0; i < s.size(); ++i) {
    if (s[i] > threshold && s[i] > 0.0) kept.push_back(i);
  }
  const int rank = static_cast<int>(kept.size());
  Eigen::MatrixXd J0(rank, 6 * n);
  Eigen::VectorXd r0(rank);
  for (int k = 0; k < rank; ++k) {
    const Eigen::VectorXd v = eigen.eigenvectors().col(kept[k]);
    const double sqrt_s = std::sqrt(s[kept[k]]);
    J0.row(k) = sqrt_s * v.transpose();
    r0[k] = v.dot(g) / sqrt_s;
  }
  return std::unique_ptr<MarginalizationPrior>(
      new MarginalizationPrior(std::move(J0), std::move(r0), keyframe_ids, linearization_points,
                               first_estimate_jacobian));
}

MarginalizationPrior::MarginalizationPrior(Eigen::MatrixXd J0, Eigen::VectorXd r0, std::vector<int> keyframe_ids,
                                           std::vector<Pose> x0, bool first_estimate_jacobian)
    : J0_(std::move(J0)),
      r0_(std::move(r0)),
      keyframe_ids_(std::move(keyframe_ids)),
      x0_(std::move(x0)),
      first_estimate_jacobian_(first_estimate_jacobian) {
  set_num_residuals(static_cast<int>(r0_.size()));
  for (std::size_t i = 0; i < keyframe_ids_.size(); ++i) mutable_parameter_block_sizes()->push_back(7);
}

bool MarginalizationPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int n = static_cast<int>(x0_.size());
  const int m = rank();
  const PoseManifold manifold;
  Eigen::VectorXd dx(6 * n);
  for (int i = 0; i < n; ++i) {
    // Use the quaternion of x in x0's hemisphere: -q is the same rotation.
    Pose x = Eigen::Map<const Pose>(parameters[i]);
    if (x.tail<4>().dot(x0_[i].tail<4>()) < 0.0) x.tail<4>() *= -1.0;
    manifold.Minus(x.data(), x0_[i].data(), dx.data() + 6 * i);
  }
  Eigen::Map<Eigen::VectorXd>(residuals, m) = r0_ + J0_ * dx;
  if (jacobians == nullptr) return true;
  for (int i = 0; i < n; ++i) {
    if (jacobians[i] == nullptr) continue;
    // d (x (-) x0) / d delta for x * Exp(delta) is J_r^-1(x (-) x0) (J0 alone
    // with first-estimate Jacobians); lift with MinusJacobian(x) like every
    // analytic Jacobian here (for the flipped quaternion the sign change of dq
    // cancels that of MinusJacobian).
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor>> J(jacobians[i], m, 7);
    if (first_estimate_jacobian_) {
      J = J0_.middleCols<6>(6 * i) * PoseManifold::MinusJacobianAt(parameters[i]);
    } else {
      const Vector6d dxi = dx.segment<6>(6 * i);
      J = J0_.middleCols<6>(6 * i) * SE3RightJacobianInverse(dxi) * PoseManifold::MinusJacobianAt(parameters[i]);
    }
  }
  return true;
}

}  // namespace pdlvo
