#pragma once
// LiDAR-to-camera data association: the scan (optionally deskewed) projected
// into every camera, keeping projections in front of the camera, inside the
// image and its mask, and not hidden behind a nearer surface.
#include <vector>

#include "camera/rig.h"
#include "geometry/se3.h"
#include "lidar/lidar_deskew.h"
#include "lidar/lidar_scan.h"

namespace pdlvo {

struct LidarProjection {
  Eigen::Vector2d pixel;  // level 0, sub-pixel
  double depth;           // z in the camera
  int point_index;        // into the (deskewed) scan
};

struct ProjectionOptions {
  double min_depth_m = 0.5;
  double max_depth_m = 80.0;
  // Occlusion test, a z-buffer of about a pixel: a projection is dropped
  // when another one within occlusion_radius_px is nearer by more than
  // occlusion_ratio (it belongs to a surface behind). Measured on the
  // scenarios (docs/measurements.md): radius 1 px gives 0.12% outliers on campus_day and
  // 0.11% on front_textureless, radius 3 px 0.40% and 1.08% (a wide test
  // removes the background neighbours that reveal a depth edge to the
  // selection's consistency test).
  double occlusion_radius_px = 1.0;
  double occlusion_ratio = 0.1;
};

// Per camera, the projections of the scan that survive the tests above,
// ordered by point index. NaN points are skipped.
std::vector<std::vector<LidarProjection>> ProjectScan(const LidarScan& scan, const Rig& rig,
                                                      const ProjectionOptions& options);

// The same through each camera's T_cam_body at its capture time
// (CaptureExtrinsics), for a scan in the LiDAR frame at the frame time
// (deskewed): depths are then those each camera saw when it took its image.
std::vector<std::vector<LidarProjection>> ProjectScan(const LidarScan& scan, const Rig& rig,
                                                      const std::vector<Eigen::Isometry3d>& T_cam_body,
                                                      const ProjectionOptions& options);


}  // namespace pdlvo
