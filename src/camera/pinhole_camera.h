#pragma once
// Pinhole camera on undistorted images.
//
// Pixel convention (docs/design.md 3): integer coordinates are pixel centres, so the
// image covers [-0.5, width - 0.5] x [-0.5, height - 0.5]. Pyramid level k is
// made by 2x2 averaging: u_k = (u_0 + 0.5) / 2^k - 0.5, fx_k = fx / 2^k,
// cx_k = (cx + 0.5) / 2^k - 0.5, width_k = floor(width / 2^k).
#include <Eigen/Core>

namespace pdlvo {

struct PinholeCamera {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;

  // Projection of a point in the camera frame (z forward). Valid for z > 0; the
  // caller checks that. Templated so that ceres::Jet can flow through it.
  template <typename T>
  Eigen::Matrix<T, 2, 1> Project(const Eigen::Matrix<T, 3, 1>& p) const {
    const T inv_z = T(1.0) / p.z();
    return {T(fx) * p.x() * inv_z + T(cx), T(fy) * p.y() * inv_z + T(cy)};
  }

  // d Project / d p (2x3).
  Eigen::Matrix<double, 2, 3> ProjectJacobian(const Eigen::Vector3d& p) const {
    const double inv_z = 1.0 / p.z();
    const double inv_z2 = inv_z * inv_z;
    Eigen::Matrix<double, 2, 3> J;
    J << fx * inv_z, 0.0, -fx * p.x() * inv_z2,  //
        0.0, fy * inv_z, -fy * p.y() * inv_z2;
    return J;
  }

  // The point at depth z = depth (not range) seen at pixel uv.
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv, double depth) const;

  // True if uv lies in [border, width - 1 - border] x [border, height - 1 - border],
  // i.e. bilinear interpolation at uv reads only pixels at least `border`
  // pixels inside the image.
  bool IsInside(const Eigen::Vector2d& uv, double border = 0.0) const;

  // The same camera on pyramid level `level` (0 = full resolution).
  PinholeCamera AtLevel(int level) const;

  // Pixel coordinate conversions between level 0 and level `level`.
  static Eigen::Vector2d ToLevel(const Eigen::Vector2d& uv0, int level);
  static Eigen::Vector2d FromLevel(const Eigen::Vector2d& uvk, int level);
};

}  // namespace pdlvo
