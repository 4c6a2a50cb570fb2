#pragma once
// NCLT's "SSC" 6-DoF poses: [x, y, z, roll, pitch, yaw] with
//   T = [R | t],  t = (x, y, z),  R = Rz(yaw) * Ry(pitch) * Rx(roll),
// i.e. p_a = R * p_b + t for the pose of frame b in frame a (T_a_b).
// NCLT stores angles in radians in its ground-truth files and in degrees in its
// calibration files (x_lb3_c<k>.csv, x_body_lb3); both forms are provided.
//
// Angle ranges on the way back: roll, yaw in [-pi, pi], pitch in [-pi/2, pi/2].
// At pitch = +-pi/2 (gimbal lock; NCLT's raw Ladybug3 cameras sit close to it)
// only roll - yaw (pitch = +pi/2) or roll + yaw (pitch = -pi/2) is defined; the
// conversion then returns roll = 0. Either way XyzRpyToIsometry of the result
// gives back the same rotation.
#include <Eigen/Geometry>

#include "geometry/se3.h"

namespace pdlvo {

// xyzrpy: metres and radians.
Eigen::Isometry3d XyzRpyToIsometry(const Vector6d& xyzrpy);
Vector6d IsometryToXyzRpy(const Eigen::Isometry3d& T);

// xyzrpy: metres and degrees.
Eigen::Isometry3d XyzRpyDegreesToIsometry(const Vector6d& xyzrpy_deg);
Vector6d IsometryToXyzRpyDegrees(const Eigen::Isometry3d& T);

// R = Rz(yaw) * Ry(pitch) * Rx(roll), radians.
Eigen::Matrix3d RpyRotation(double roll, double pitch, double yaw);

}  // namespace pdlvo
