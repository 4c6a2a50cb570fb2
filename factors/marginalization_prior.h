#pragma once
// The linear prior a marginalised keyframe leaves behind (docs/design.md 4.4):
//
//   r(x) = r0 + J0 * (x (-) x0),   J0 = S^1/2 V^T,   r0 = S^-1/2 V^T g,
//
// over the pose blocks of the keyframes it connects, where H = V S V^T and g
// are the information matrix and gradient (of 1/2 |r|^2, in the tangent
// coordinates of the right perturbation) left after the Schur complement, at
// the linearisation points x0. Eigenvalues at or below a threshold relative to
// the largest (photometric H reach 1e6..1e10, so round-off alone puts the
// unobservable directions far above any fixed small number) are dropped, so
// the prior keeps H's null space (e.g. the gauge) and has rank(H) residuals.
// x (-) x0 is taken between rotations of the same quaternion hemisphere, so a
// pose block rewritten with -q is the same pose to the prior.
// Its cost 1/2 |r|^2 equals the quadratic model 1/2 dx^T H dx + g^T dx + const
// with dx = x (-) x0 (up to g's part in the null space, which is dropped).
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace pdlvo {

class MarginalizationPrior final : public ceres::CostFunction {
 public:
  using Pose = Eigen::Matrix<double, 7, 1>;

  // H: 6n x 6n symmetric positive semi-definite, g: 6n, one (id, x0) per block
  // in the order of H's blocks. Raises InputError on inconsistent sizes or
  // non-finite input; returns a prior with zero residuals if nothing is kept.
  // With first_estimate_jacobian, the Jacobian is J0 wherever x is (the
  // residual stays r0 + J0 (x (-) x0)): its null space is then x0's gauge,
  // the one of photometric residuals with first-estimate Jacobians
  // (factors/photometric_factor.h, BAResidual).
  static std::unique_ptr<MarginalizationPrior> FromInformation(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                                               const std::vector<int>& keyframe_ids,
                                                               const std::vector<Pose>& linearization_points,
                                                               double relative_eigenvalue_threshold = 1e-8,
                                                               bool first_estimate_jacobian = false);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const std::vector<int>& keyframe_ids() const { return keyframe_ids_; }
  const std::vector<Pose>& linearization_points() const { return x0_; }
  const Eigen::MatrixXd& J0() const { return J0_; }
  const Eigen::VectorXd& r0() const { return r0_; }
  int rank() const { return static_cast<int>(r0_.size()); }

 private:
  MarginalizationPrior(Eigen::MatrixXd J0, Eigen::VectorXd r0, std::vector<int> keyframe_ids, std::vector<Pose> x0,
                       bool first_estimate_jacobian);

  Eigen::MatrixXd J0_;
  Eigen::VectorXd r0_;
  std::vector<int> keyframe_ids_;
  std::vector<Pose> x0_;
  bool first_estimate_jacobian_;
};

}  // namespace pdlvo
