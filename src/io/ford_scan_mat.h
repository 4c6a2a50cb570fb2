#pragma once
// The Ford Campus dataset's own scan files, SCANS/Scan%04d.mat (MATLAB v5/v7,
// as MATLAB's save writes them), read with libmatio when pdlvo is built with
// it (PDLVO_HAVE_MATIO; CMake finds matio through pkg-config).
//
// Each file holds one struct variable SCAN. The fields used, as Ford's
// create_ijrr_dataset.m writes them:
//   XYZ               3 x N   the motion-compensated scan in the LiDAR frame, metres
//   reflectivity      N       optional, 0..255 (calibrated intensity)
//   timestamp_laser   1       microseconds (Unix time)
//   timestamp_camera  1       microseconds: the paired image's time
//   image_index       1       the paired image's number, IMAGES/Cam<k>/image%04d.ppm
//   X_wv              6       optional: the vehicle's pose in the local world frame at
//                             timestamp_camera, [x y z roll pitch heading] (metres,
//                             radians, SSC: R = Rz(heading) Ry(pitch) Rx(roll))
// Other fields (X_ws, Cam) are ignored. Any numeric MATLAB class is accepted.
#include <optional>
#include <string>

#include "geometry/se3.h"
#include "lidar/lidar_scan.h"

namespace pdlvo {

// True when this build reads .mat files.
bool FordMatSupported();

struct FordMatScan {
  double timestamp_laser_us = 0.0;
  double timestamp_camera_us = 0.0;
  int image_index = 0;
  std::optional<Vector6d> x_wv;
  LidarScan scan;  // empty unless asked for
};

// Reads SCAN from `path`; with_points = false leaves FordMatScan::scan empty.
// Points with a non-finite coordinate are dropped; intensity = reflectivity /
// 255 (0 without the field). Raises InputError naming the file when it is
// missing, not a MAT file (or truncated), has no struct SCAN, lacks a field,
// has a field of the wrong size or a non-finite time, pose or reflectivity,
// and, in a build without matio, always (saying how to get one, or to convert
// the scans to PCD).
FordMatScan ReadFordMatScan(const std::string& path, bool with_points);

// Writes `scan` as SCAN in a MATLAB v5 file, as Ford's scripts lay it out
// (compressed: zlib, as MATLAB's save does by default); for tests and
// converters. InputError when the build has no matio or the file cannot be
// written.
void WriteFordMatScan(const FordMatScan& scan, const std::string& path, bool compressed = false);

}  // namespace pdlvo
