#include "camera/pinhole_camera.h"

#include <glog/logging.h>

namespace pdlvo {

Eigen::Vector3d PinholeCamera::Unproject(const Eigen::Vector2d& uv, double depth) const {
  return {depth * (uv.x() - cx) / fx, depth * (uv.y() - cy) / fy, depth};
}

bool PinholeCamera::IsInside(const Eigen::Vector2d& uv, double border) const {
  return uv.x() >= border && uv.y() >= border && uv.x() <= width - 1 - border &&
         uv.y() <= height - 1 - border;
}

PinholeCamera PinholeCamera::AtLevel(int level) const {
  CHECK(level >= 0 && level < 30) << level;
  const double s = 1.0 / static_cast<double>(1 << level);
  PinholeCamera c;
  c.width = width >> level;
  c.height = height >> level;
  c.fx = fx * s;
  c.fy = fy * s;
  c.cx = (cx + 0.5) * s - 0.5;
  c.cy = (cy + 0.5) * s - 0.5;
  return c;
}

Eigen::Vector2d PinholeCamera::ToLevel(const Eigen::Vector2d& uv0, int level) {
  CHECK(level >= 0 && level < 30) << level;
  const double s = 1.0 / static_cast<double>(1 << level);
  return (uv0.array() + 0.5) * s - 0.5;
}

Eigen::Vector2d PinholeCamera::FromLevel(const Eigen::Vector2d& uvk, int level) {
  CHECK(level >= 0 && level < 30) << level;
  const double s = static_cast<double>(1 << level);
  return (uvk.array() + 0.5) * s - 0.5;
}

}  // namespace pdlvo
