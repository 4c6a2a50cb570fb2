#pragma once
// Motion distortion of spinning LiDAR scans: each point is measured at its
// own time, the scan is wanted as if taken at once.
#include "camera/rig.h"
#include "geometry/se3.h"
#include "lidar/lidar_scan.h"

namespace pdlvo {

// Constant-velocity deskew: a point measured at time t (relative to the frame
// time) is moved by Exp((t - to_time) * twist) into the sensor frame at
// `to_time` (relative to the frame time too), where twist = [v; w] is the
// sensor's velocity in its own frame (right perturbation, docs/design.md 3);
// times are rounded to 20 us. The points of a scan without per-point times
// count as measured at the frame time: returned as they are for to_time 0,
// else all moved by Exp(-to_time * twist).
LidarScan DeskewScan(const LidarScan& scan, const Vector6d& twist_lidar, double to_time = 0.0);

// The body's twist carried into the LiDAR frame (Ad(T_lidar_body) twist): the
// motion DeskewScan needs.
Vector6d LidarTwist(const Rig& rig, const Vector6d& twist_body);

}  // namespace pdlvo
