#pragma once
// SO(3) and SE(3) on Eigen.
//
// Conventions (docs/design.md 3): T_a_b maps points from frame b into frame a. The
// SE(3) tangent is xi = [rho; phi] (translation part first) and
// Exp(xi) = [Exp(phi), J_l(phi) rho; 0, 1]. Poses are stored as 7 doubles
// [tx, ty, tz, qx, qy, qz, qw], which is also Eigen's quaternion memory layout.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pdlvo {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Skew-symmetric matrix: Hat(a) * b == a.cross(b).
inline Eigen::Matrix3d Hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}
Eigen::Vector3d Vee(const Eigen::Matrix3d& m);

// SO(3) exponential as a unit quaternion and as a matrix.
Eigen::Quaterniond SO3ExpQuaternion(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3Exp(const Eigen::Vector3d& phi);

// Rotation vector of q without choosing a hemisphere: the angle is in [0, 2*pi)
// and q, -q give different vectors, so SO3ExpQuaternion(QuaternionLog(q)) == q
// exactly, sign included. q need not be of unit norm (the result depends on its
// direction only).
Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q);

// Rotation vector with angle in [0, pi] (the principal logarithm).
Eigen::Vector3d SO3Log(const Eigen::Quaterniond& q);
Eigen::Vector3d SO3Log(const Eigen::Matrix3d& R);

// Jacobians of SO(3): Exp(phi + d) ~= Exp(J_l(phi) d) Exp(phi)
//                                  ~= Exp(phi) Exp(J_r(phi) d),  J_r(phi) = J_l(-phi).
Eigen::Matrix3d SO3LeftJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3LeftJacobianInverse(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3RightJacobianInverse(const Eigen::Vector3d& phi);

Eigen::Isometry3d SE3Exp(const Vector6d& xi);
// Principal logarithm (rotation angle in [0, pi]).
Vector6d SE3Log(const Eigen::Isometry3d& T);

// Adjoint for the [rho; phi] tangent: T * Exp(xi) * T^-1 == Exp(Adjoint(T) * xi).
Matrix6d SE3Adjoint(const Eigen::Isometry3d& T);

// Jacobians of SE(3): Exp(xi + d) ~= Exp(J_l(xi) d) Exp(xi) ~= Exp(xi) Exp(J_r(xi) d).
Matrix6d SE3LeftJacobian(const Vector6d& xi);
Matrix6d SE3LeftJacobianInverse(const Vector6d& xi);
Matrix6d SE3RightJacobian(const Vector6d& xi);
Matrix6d SE3RightJacobianInverse(const Vector6d& xi);

// Pose storage <-> transform. PoseFromArray normalises the quaternion.
Eigen::Isometry3d PoseFromArray(const double* x);
void PoseToArray(const Eigen::Isometry3d& T, double* x);
Eigen::Matrix<double, 7, 1> PoseToVector(const Eigen::Isometry3d& T);

// A transform from rotation and translation (rotation orthonormalised through
// a quaternion so that Isometry3d stays a rigid motion).
Eigen::Isometry3d MakeIsometry(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
Eigen::Isometry3d MakeIsometry(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);

}  // namespace pdlvo
