#include "geometry/xyz_rpy_pose.h"

#include <cmath>

namespace pdlvo {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

Eigen::Matrix3d RpyRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d XyzRpyToIsometry(const Vector6d& xyzrpy) {
  return MakeIsometry(RpyRotation(xyzrpy[3], xyzrpy[4], xyzrpy[5]), xyzrpy.head<3>());
}

Vector6d IsometryToXyzRpy(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  // R = Rz(h) Ry(p) Rx(r):  R(2,0) = -sin p,  R(2,1) = cos p sin r,  R(2,2) = cos p cos r,
  //                         R(0,0) = cos h cos p,  R(1,0) = sin h cos p.
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), cos_pitch);
  double roll = 0.0;
  double yaw = 0.0;
  if (cos_pitch > 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: with roll = 0, R(0,1) = -sin h and R(1,1) = cos h for both signs of pitch.
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  Vector6d x;
  x << T.translation(), roll, pitch, yaw;
  return x;
}

Eigen::Isometry3d XyzRpyDegreesToIsometry(const Vector6d& xyzrpy_deg) {
  Vector6d x = xyzrpy_deg;
  x.tail<3>() *= kDegToRad;
  return XyzRpyToIsometry(x);
}

Vector6d IsometryToXyzRpyDegrees(const Eigen::Isometry3d& T) {
  Vector6d x = IsometryToXyzRpy(T);
  x.tail<3>() /= kDegToRad;
  return x;
}

}  // namespace pdlvo
