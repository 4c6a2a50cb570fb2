#include "odometry/frontend/lidar_projection.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "odometry/frontend/pixel_buckets.h"

namespace pdlvo {

std::vector<std::vector<LidarProjection>> ProjectScan(const LidarScan& scan, const Rig& rig,
                                                      const ProjectionOptions& options) {
  std::vector<Eigen::Isometry3d> T_cam_body;
  for (const RigCamera& cam : rig.cameras) T_cam_body.push_back(cam.T_cam_body);
  return ProjectScan(scan, rig, T_cam_body, options);
}

std::vector<std::vector<LidarProjection>> ProjectScan(const LidarScan& scan, const Rig& rig,
                                                      const std::vector<Eigen::Isometry3d>& T_cam_body,
                                                      const ProjectionOptions& options) {
  CHECK_EQ(static_cast<int>(T_cam_body.size()), rig.num_cameras());
  std::vector<std::vector<LidarProjection>> out(rig.num_cameras());
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const RigCamera& cam = rig.cameras[c];
    const PinholeCamera& K = cam.intrinsics;
    const Eigen::Isometry3d T_cam_lidar = T_cam_body[c] * rig.T_body_lidar;
    std::vector<LidarProjection> candidates;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const auto& p = scan.points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      const Eigen::Vector3d q = T_cam_lidar * Eigen::Vector3d(p.x, p.y, p.z);
      if (q.z() < options.min_depth_m || q.z() > options.max_depth_m) continue;
      const Eigen::Vector2d uv = K.Project(q);
      if (!K.IsInside(uv)) continue;
      // uv >= 0 inside the image, so truncating uv + 0.5 rounds to the nearest pixel.
      // NOLINTNEXTLINE(bugprone-incorrect-roundings)
      if (!cam.mask.empty() && cam.mask.at<uint8_t>(static_cast<int>(uv.y() + 0.5), static_cast<int>(uv.x() + 0.5)) == 0)
        continue;
      candidates.push_back({uv, q.z(), static_cast<int>(i)});
    }
    // Occlusion: nearest depth in a window, from a coarse grid of buckets.
    const double r = options.occlusion_radius_px;
    const int cell = std::max(1, static_cast<int>(std::ceil(r)));
    const PixelBuckets buckets(K.width, K.height, cell, static_cast<int>(candidates.size()),
                               [&candidates](int k) { return candidates[k].pixel; });
    const int gw = buckets.grid_width(), gh = buckets.grid_height();
    for (const LidarProjection& p : candidates) {
      const int bx = buckets.CellX(p.pixel.x()), by = buckets.CellY(p.pixel.y());
      bool hidden = false;
      for (int y = std::max(0, by - 1); y <= std::min(gh - 1, by + 1) && !hidden; ++y) {
        for (int x = std::max(0, bx - 1); x <= std::min(gw - 1, bx + 1) && !hidden; ++x) {
          for (const int* k = buckets.begin(x, y); k != buckets.end(x, y); ++k) {
            const LidarProjection& o = candidates[*k];
            if (o.depth < p.depth * (1.0 - options.occlusion_ratio) && (o.pixel - p.pixel).squaredNorm() <= r * r) {
              hidden = true;
              break;
            }
          }
        }
      }
      if (!hidden) out[c].push_back(p);
    }
  }
  return out;
}

}  // namespace pdlvo
