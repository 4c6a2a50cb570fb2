#pragma once
// The pose manifold of docs/design.md 3 as a ceres::Manifold.
//
// Ambient: x = [t; q] = [tx, ty, tz, qx, qy, qz, qw] (7). Tangent: delta = [rho; phi] (6).
// Right perturbation:  x (+) delta = x * Exp(delta),  y (-) x = Log(x^-1 * y).
// Minus does not pick a quaternion hemisphere, so Plus(x, Minus(y, x)) == y for
// either sign of y's quaternion; for y near x (all uses in optimisation) it is
// the principal logarithm.
#include <ceres/manifold.h>

#include "geometry/se3.h"

namespace pdlvo {

class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  // 7x6 row-major d(x (+) delta)/d delta at delta = 0.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  // 6x7 row-major d(y (-) x)/dy at y = x.
  bool MinusJacobian(const double* x, double* jacobian) const override;

  // The same Jacobians as Eigen matrices, for lifting tangent Jacobians:
  // J_ambient = J_tangent * MinusJacobian(x).
  static Eigen::Matrix<double, 7, 6, Eigen::RowMajor> PlusJacobianAt(const double* x);
  static Eigen::Matrix<double, 6, 7, Eigen::RowMajor> MinusJacobianAt(const double* x);

  // J_tangent * MinusJacobian(x) using its block structure [R^T, 0; 0, 2 L(q)^T],
  // for callers that already hold R and q of x.
  template <int Rows>
  static Eigen::Matrix<double, Rows, 7> Lift(const Eigen::Matrix<double, Rows, 6>& J_tangent,
                                             const Eigen::Matrix3d& R, const Eigen::Quaterniond& q) {
    Eigen::Matrix<double, Rows, 7> J;
    J.template leftCols<3>().noalias() = J_tangent.template leftCols<3>() * R.transpose();
    J.template rightCols<4>().noalias() =
        (2.0 * J_tangent.template rightCols<3>()) * QuaternionLeftVectorProduct(q).transpose();
    return J;
  }

  // q (x) [v; 0] == QuaternionLeftVectorProduct(q) * v, rows ordered (x, y, z, w).
  static Eigen::Matrix<double, 4, 3> QuaternionLeftVectorProduct(const Eigen::Quaterniond& q) {
    const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
    Eigen::Matrix<double, 4, 3> m;
    m << w, -z, y,  //
        z, w, -x,   //
        -y, x, w,   //
        -x, -y, -z;
    return m;
  }
};

}  // namespace pdlvo
