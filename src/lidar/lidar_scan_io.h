#pragma once
// PCD files of LiDAR scans (docs/design.md 5): binary, float fields x y z intensity
// and optionally t. Reading also accepts ASCII and binary_compressed PCD.
#include <string>

#include "lidar/lidar_scan.h"

namespace pdlvo {

// Whether a PCD must have the field intensity (kOptional: intensity 0 without it,
// for clouds saved as pcl::PointXYZ, e.g. the Ford scans the paper's code reads).
enum class PcdIntensity { kRequired, kOptional };

// Raises InputError naming the file on a missing, truncated or malformed file,
// on missing or non-float32 x/y/z/intensity fields, on impossible sizes in the
// header, and on non-finite intensity or time. Points with non-finite
// coordinates (missing returns of organised clouds) are dropped.
LidarScan ReadPcdScan(const std::string& path, PcdIntensity intensity = PcdIntensity::kRequired);

// The same from the bytes of a PCD file held in memory; `path` only names it in
// error messages.
LidarScan ParsePcdScan(const std::string& bytes, const std::string& path,
                       PcdIntensity intensity = PcdIntensity::kRequired);

// The header of a binary PCD of `points` points with the float fields x y z
// intensity (and t), up to and including "DATA binary\n".
std::string BinaryPcdHeader(std::size_t points, bool with_time);

// Binary PCD; the field t is written when the scan has times.
void WritePcdScan(const LidarScan& scan, const std::string& path);

}  // namespace pdlvo
