#include "geometry/se3.h"

#include <cmath>

namespace pdlvo {
namespace {

// Below this angle the exponential and logarithm use Taylor series.
constexpr double kSmallAngle = 1e-4;
// The Jacobians' coefficients cancel catastrophically for small angles (down to
// theta^5 in Q); below this angle they use their series to theta^6, whose
// truncation error (theta^8 terms) is below 1e-16 here.
constexpr double kSeriesAngle = 0.1;

// Q(rho, phi) of the SE(3) left Jacobian (Barfoot, State Estimation for
// Robotics, eq. 7.86), with its Taylor expansion near zero rotation.
Eigen::Matrix3d SE3LeftJacobianQ(const Eigen::Vector3d& rho, const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double t2 = theta * theta;
  double c1, c2, c3;
  if (theta < kSeriesAngle) {
    const double t4 = t2 * t2, t6 = t4 * t2;
    c1 = 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t6 / 362880.0;
    c2 = 1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0 - t6 / 3628800.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0 + t4 / 120960.0 - t6 / 9979200.0;
  } else {
    const double s = std::sin(theta), c = std::cos(theta);
    c1 = (theta - s) / (t2 * theta);
    c2 = (t2 + 2.0 * c - 2.0) / (2.0 * t2 * t2);
    c3 = (2.0 * theta - 3.0 * s + theta * c) / (2.0 * t2 * t2 * theta);
  }
  const Eigen::Matrix3d P = Hat(phi);
  const Eigen::Matrix3d R = Hat(rho);
  const Eigen::Matrix3d PR = P * R, RP = R * P, PRP = PR * P;
  return 0.5 * R + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) +
         c3 * (PRP * P + P * PRP);
}

}  // namespace

Eigen::Vector3d Vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

Eigen::Quaterniond SO3ExpQuaternion(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  double imag_factor, real;
  if (theta < kSmallAngle) {
    const double t2 = theta * theta;
    imag_factor = 0.5 - t2 / 48.0;
    real = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
  } else {
    imag_factor = std::sin(0.5 * theta) / theta;
    real = std::cos(0.5 * theta);
  }
  Eigen::Quaterniond q(real, imag_factor * phi.x(), imag_factor * phi.y(), imag_factor * phi.z());
  return q.normalized();
}

Eigen::Matrix3d SO3Exp(const Eigen::Vector3d& phi) { return SO3ExpQuaternion(phi).toRotationMatrix(); }

Eigen::Vector3d QuaternionLog(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double vn = v.norm();
  const double w = q.w();
  if (vn == 0.0) {
    // Identity, or the rotation by 2 pi that -identity stands for (any axis).
    return w >= 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(2.0 * M_PI, 0.0, 0.0);
  }
  if (vn < kSmallAngle * std::abs(w)) {
    // angle = 2 atan(vn / w) ~= 2 vn / w (1 - vn^2 / (3 w^2)); w > 0 here for
    // small angles of the +q hemisphere, w < 0 gives angles near 2 pi below.
    if (w > 0.0) {
      const double r2 = (vn * vn) / (w * w);
      return (2.0 / w) * (1.0 - r2 / 3.0) * v;
    }
  }
  const double angle = 2.0 * std::atan2(vn, w);  // in [0, 2 pi)
  return (angle / vn) * v;
}

Eigen::Vector3d SO3Log(const Eigen::Quaterniond& q) {
  return QuaternionLog(q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q);
}

Eigen::Vector3d SO3Log(const Eigen::Matrix3d& R) { return SO3Log(Eigen::Quaterniond(R)); }

Eigen::Matrix3d SO3LeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double t2 = theta * theta;
  double a, b;
  if (theta < kSeriesAngle) {
    const double t4 = t2 * t2, t6 = t4 * t2;
    a = 0.5 - t2 / 24.0 + t4 / 720.0 - t6 / 40320.0;
    b = 1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0 - t6 / 362880.0;
  } else {
    a = (1.0 - std::cos(theta)) / t2;
    b = (theta - std::sin(theta)) / (t2 * theta);
  }
  const Eigen::Matrix3d P = Hat(phi);
  return Eigen::Matrix3d::Identity() + a * P + b * P * P;
}

Eigen::Matrix3d SO3LeftJacobianInverse(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const double t2 = theta * theta;
  double b;
  if (theta < kSeriesAngle) {
    const double t4 = t2 * t2, t6 = t4 * t2;
    b = 1.0 / 12.0 + t2 / 720.0 + t4 / 30240.0 + t6 / 1209600.0;
  } else {
    b = 1.0 / t2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  }
  const Eigen::Matrix3d P = Hat(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * P + b * P * P;
}

Eigen::Matrix3d SO3RightJacobian(const Eigen::Vector3d& phi) { return SO3LeftJacobian(-phi); }

Eigen::Matrix3d SO3RightJacobianInverse(const Eigen::Vector3d& phi) {
  return SO3LeftJacobianInverse(-phi);
}

Eigen::Isometry3d SE3Exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  return MakeIsometry(SO3ExpQuaternion(phi), SO3LeftJacobian(phi) * rho);
}

Vector6d SE3Log(const Eigen::Isometry3d& T) {
  const Eigen::Vector3d phi = SO3Log(Eigen::Matrix3d(T.linear()));
  Vector6d xi;
  xi.head<3>() = SO3LeftJacobianInverse(phi) * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

Matrix6d SE3Adjoint(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = Hat(T.translation()) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

Matrix6d SE3LeftJacobian(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  const Eigen::Matrix3d J = SO3LeftJacobian(phi);
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = J;
  out.topRightCorner<3, 3>() = SE3LeftJacobianQ(rho, phi);
  out.bottomRightCorner<3, 3>() = J;
  return out;
}

Matrix6d SE3LeftJacobianInverse(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  const Eigen::Matrix3d Jinv = SO3LeftJacobianInverse(phi);
  Matrix6d out = Matrix6d::Zero();
  out.topLeftCorner<3, 3>() = Jinv;
  out.topRightCorner<3, 3>() = -Jinv * SE3LeftJacobianQ(rho, phi) * Jinv;
  out.bottomRightCorner<3, 3>() = Jinv;
  return out;
}

Matrix6d SE3RightJacobian(const Vector6d& xi) { return SE3LeftJacobian(-xi); }

Matrix6d SE3RightJacobianInverse(const Vector6d& xi) { return SE3LeftJacobianInverse(-xi); }

Eigen::Isometry3d PoseFromArray(const double* x) {
  Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  return MakeIsometry(q.normalized(), Eigen::Vector3d(x[0], x[1], x[2]));
}

void PoseToArray(const Eigen::Isometry3d& T, double* x) {
  const Eigen::Quaterniond q(T.linear());
  x[0] = T.translation().x();
  x[1] = T.translation().y();
  x[2] = T.translation().z();
  x[3] = q.x();
  x[4] = q.y();
  x[5] = q.z();
  x[6] = q.w();
}

Eigen::Matrix<double, 7, 1> PoseToVector(const Eigen::Isometry3d& T) {
  Eigen::Matrix<double, 7, 1> x;
  PoseToArray(T, x.data());
  return x;
}

Eigen::Isometry3d MakeIsometry(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return MakeIsometry(Eigen::Quaterniond(R), t);
}

Eigen::Isometry3d MakeIsometry(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace pdlvo
