#include "odometry/frontend/lidar_projection.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
  std::vector<LidarProjection> candidates;  // of one camera; its memory serves them all
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const RigCamera& cam = rig.cameras[c];
    const PinholeCamera& K = cam.intrinsics;
    const Eigen::Isometry3d T_cam_lidar = T_cam_body[c] * rig.T_body_lidar;
    candidates.clear();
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
    // Occlusion: nearest depth within the radius, from a grid of buckets.
    // The cells are at least kMinCellPx wide: a cell per pixel would make
    // the grid (half a million cells for 616x808) cost more than the search.
    constexpr int kMinCellPx = 8;
    const double r = options.occlusion_radius_px;
    const int cell = std::max(kMinCellPx, static_cast<int>(std::ceil(r)));
    const PixelBuckets buckets(K.width, K.height, cell, static_cast<int>(candidates.size()),
                               [&candidates](int k) { return candidates[k].pixel; });
    const int gw = buckets.grid_width(), gh = buckets.grid_height();
    // The nearest depth in each cell: a cell whose nearest point is not in
    // front of p hides nothing of it, and its points need no test (most
    // cells, where p's neighbours lie on p's own surface).
    std::vector<double> nearest(static_cast<std::size_t>(gw) * gh, std::numeric_limits<double>::infinity());
    for (const LidarProjection& p : candidates) {
      double& d = nearest[static_cast<std::size_t>(buckets.CellY(p.pixel.y())) * gw + buckets.CellX(p.pixel.x())];
      d = std::min(d, p.depth);
    }
    out[c].reserve(candidates.size());
    for (const LidarProjection& p : candidates) {
      // The cells that overlap the square of half-width r around p.
      const int x0 = std::max(0, buckets.CellX(std::max(0.0, p.pixel.x() - r)));
      const int x1 = std::min(gw - 1, buckets.CellX(p.pixel.x() + r));
      const int y0 = std::max(0, buckets.CellY(std::max(0.0, p.pixel.y() - r)));
      const int y1 = std::min(gh - 1, buckets.CellY(p.pixel.y() + r));
      const double occluding = p.depth * (1.0 - options.occlusion_ratio);  // nearer than this hides p
      bool hidden = false;
      for (int y = y0; y <= y1 && !hidden; ++y) {
        for (int x = x0; x <= x1 && !hidden; ++x) {
          if (!(nearest[static_cast<std::size_t>(y) * gw + x] < occluding)) continue;
          for (const int* k = buckets.begin(x, y); k != buckets.end(x, y); ++k) {
            const LidarProjection& o = candidates[*k];
            if (o.depth < occluding && (o.pixel - p.pixel).squaredNorm() <= r * r) {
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
