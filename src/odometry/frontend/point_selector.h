#pragma once
// DSO-style selection of the keyframe points that get LiDAR depth.
//
// Candidates are LiDAR projections (sub-pixel, with the LiDAR's own depth, so
// no depth is interpolated) where the image gradient exceeds an adaptive
// threshold (the median gradient of the surrounding block plus a constant, as
// DSO does), whose LiDAR neighbours agree on the depth (no depth
// discontinuity), and whose pattern is not saturated. A budget for the whole
// rig is shared among the cameras by their number of candidates (a blinded or
// textureless camera gives its share to the others). Within a camera the
// candidates whose depth also agrees with the scan lines above and below are
// spread over the image first, by keeping the strongest candidate per grid
// cell with the cell size chosen to meet the camera's quota; the others fill
// what is left of it the same way.
#include <vector>

#include "camera/depth_point.h"
#include "camera/rig.h"
#include "image/image.h"
#include "odometry/frontend/lidar_projection.h"

namespace pdlvo {

struct SelectionOptions {
  int target_total = 2000;            // points per keyframe, whole rig
  double gradient_offset = 7.0;       // threshold = block median + offset (intensity / pixel)
  int block_size = 32;                // pixels, for the median
  double neighbour_radius_px = 4.0;   // LiDAR neighbours that must agree on the depth
  // ... within at least this many times the median spacing of the camera's
  // LiDAR projections, where that is larger: PandaSet's narrow front camera
  // at 1920x1080 sees the Pandar64's points 6-7 pixels apart, and within
  // 4 pixels no point had two neighbours.
  double neighbour_spacings = 1.5;
  int min_neighbours = 2;
  // Candidates whose depth agrees (the same spread test) out to this many
  // times the spacing of the camera's scan lines (the median distance from a
  // projection to the nearest one more above or below it than beside it,
  // searched within 12 px: at most 12) are taken first, the others only to
  // fill the budget; 0: no preference. A spinning LiDAR's returns lie close
  // along a line and far between lines (the HDL-32E at 616 px: 0.7 and 5 px),
  // so the test above sees only the point's own line and misses depth changes
  // between lines; on full-size campus_evening those points left the path
  // 0.45% short, 0.16% with them last (docs/measurements.md).
  double line_spacings = 1.5;
  // (max - min) / min depth of the neighbourhood. Measured (docs/measurements.md): 0.02
  // keeps a tenth of the points, 0.2 lets 3.6% outliers through on campus_day.
  double max_relative_spread = 0.05;
  int border_px = 4;                  // keep the pattern inside the image
  double saturation = 250.0;          // pattern pixels at or above this are unusable
  // From pyramid level footprint_from_level up, a point's depth is the mean
  // over the LiDAR projections its pattern's footprint covers, within
  // footprint_radius x 2^k pixels at level k (footprint_depth.h); 0: every
  // level takes the point's own depth. Off by default: it mends the coarse
  // levels' length bias on campus_evening and PandaSet but loses car_speed
  // (docs/measurements.md).
  int footprint_from_level = 0;
  double footprint_radius = 3.5;
};

struct SelectionStats {
  std::vector<int> candidates;  // per camera
  std::vector<int> selected;    // per camera
  // Per camera: of `selected`, those that agree across scan lines (all of
  // them where the wider test is no wider than the narrow one:
  // line_spacings 0, or scan lines closer than the narrow radius allows).
  std::vector<int> selected_across_lines;
};

// `images` are the level-0 images of the rig's cameras (an empty image: the
// camera gives no points); `projections` from ProjectScan.
std::vector<DepthPoint> SelectPoints(const std::vector<ImageF>& images, const Rig& rig,
                                     const std::vector<std::vector<LidarProjection>>& projections,
                                     const SelectionOptions& options, SelectionStats* stats = nullptr);

// How the rig budget is shared: quotas per camera given their candidate
// counts (water filling: no camera gets more than it has; the rest is shared
// equally among the others).
std::vector<int> ShareBudget(const std::vector<int>& candidates, int total);

}  // namespace pdlvo
