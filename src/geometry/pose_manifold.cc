#include "geometry/pose_manifold.h"

namespace pdlvo {

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<const Eigen::Vector3d> t(x);
  Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  const Eigen::Vector3d rho(delta[0], delta[1], delta[2]);
  const Eigen::Vector3d phi(delta[3], delta[4], delta[5]);
  Eigen::Map<Eigen::Vector3d> t_out(x_plus_delta);
  Eigen::Map<Eigen::Quaterniond> q_out(x_plus_delta + 3);
  // x * Exp(delta) = [R, t] [Exp(phi), J_l(phi) rho] = [R Exp(phi), t + R J_l(phi) rho].
  const Eigen::Vector3d dt = q * (SO3LeftJacobian(phi) * rho);
  t_out = t + dt;
  q_out = (q * SO3ExpQuaternion(phi)).normalized();
  return true;
}

Eigen::Matrix<double, 7, 6, Eigen::RowMajor> PoseManifold::PlusJacobianAt(const double* x) {
  Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> J = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>::Zero();
  // dt/drho = R;  dq/dphi = 1/2 q (x) [I; 0] (Exp(phi) ~= [phi / 2; 1]).
  J.topLeftCorner<3, 3>() = q.toRotationMatrix();
  J.bottomRightCorner<4, 3>() = 0.5 * QuaternionLeftVectorProduct(q);
  return J;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J = PlusJacobianAt(x);
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<const Eigen::Vector3d> tx(x), ty(y);
  Eigen::Map<const Eigen::Quaterniond> qx(x + 3), qy(y + 3);
  // x^-1 y = [Rx^T Ry, Rx^T (ty - tx)]; rho = J_l(phi)^-1 times that translation.
  const Eigen::Quaterniond qx_inv = qx.conjugate();
  const Eigen::Vector3d phi = QuaternionLog(qx_inv * qy);
  const Eigen::Vector3d t_rel = qx_inv * (ty - tx);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> out(y_minus_x);
  out.head<3>() = SO3LeftJacobianInverse(phi) * t_rel;
  out.tail<3>() = phi;
  return true;
}

Eigen::Matrix<double, 6, 7, Eigen::RowMajor> PoseManifold::MinusJacobianAt(const double* x) {
  Eigen::Map<const Eigen::Quaterniond> q(x + 3);
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> J = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>::Zero();
  // drho/dt = R^T;  dphi/dq = 2 vec(q^* (x) dq), whose rows are 2 QuaternionLeftVectorProduct(q)^T
  // (the radial direction dq ~ q maps to 0, as the logarithm ignores scale).
  J.topLeftCorner<3, 3>() = q.toRotationMatrix().transpose();
  J.bottomRightCorner<3, 4>() = 2.0 * QuaternionLeftVectorProduct(q).transpose();
  return J;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J = MinusJacobianAt(x);
  return true;
}

}  // namespace pdlvo
