#pragma once
// The small text files of a Ford Campus ("ijrr") sequence and its calibration
// (the reader and what is known about the format: ford_reader.h).
//
//   x_lb3_c<n>.csv     3 rows of 4 numbers, blanks and/or commas between them:
//                      [R | t] with p_cam = R * p_lidar + t (the LiDAR frame of the
//                      scans; the paper's code calls the matrix T_c_lidar)
//   intrinsics file    one line per Ladybug3 camera, '#' starts a comment:
//                        <k> <width> <height> <fx> <fy> <cx> <cy>
//                      k = the IMAGES/Cam<k> folder number; the pinhole is the one
//                      of width x height images (Ford's PARAM(k+1).K is for
//                      1616 x 1232, the full sensor; the recorded PPMs have half
//                      the rows, see FordImageCamera)
//   Timestamp.log      a header line, then one record per image:
//                        <frame number> <number> <number> <number>
//                      the time (microseconds) is one of the last three columns
//                      (ford_reader.h says which and why)
#include <map>
#include <string>

#include "camera/pinhole_camera.h"
#include "geometry/se3.h"

namespace pdlvo {

// Largest |R R^T - I| accepted in an x_lb3_c<n>.csv: the published files give 4
// decimals, which leaves up to 1e-4 (the rotation is re-orthonormalised).
constexpr double kFordRotationTolerance = 1e-3;

// T_cam_lidar from x_lb3_c<n>.csv. Raises InputError naming the file unless it
// holds 3 rows of 4 finite numbers whose left 3x3 is a rotation (det +1,
// orthonormal to kFordRotationTolerance).
Eigen::Isometry3d ReadFordCameraMatrix(const std::string& path);

// The intrinsics file, by camera number. Raises InputError naming the file and
// line on anything but 7 numbers per line, a camera given twice, a size or focal
// length that is not positive, or a non-finite number.
std::map<int, PinholeCamera> ReadFordIntrinsics(const std::string& path);

// Timestamp.log as frame number -> time in microseconds, taken from `column`
// (1-based, 2..4). The first line is skipped when it is not a record (Ford's
// scripts skip one header line). Raises InputError naming the file and line on
// a record that is not 4 finite numbers with an integer frame number, on a
// frame number given twice, and when there is no record. (That the times
// increase is the reader's business: it skips frames that would go back.)
std::map<int, double> ReadFordTimestampLog(const std::string& path, int column);

// The pinhole of the images the reader hands out, from the intrinsics of
// `intrinsics` (for full-size images) and the size of the recorded images:
//  - recorded == intrinsics size: unchanged;
//  - recorded width == width and 2 * recorded height == height (Ford's PPMs):
//    double_rows: unchanged (the reader doubles the rows, as the paper's code);
//    otherwise the rows of the pinhole are halved as a pyramid level is,
//    fy / 2 and cy -> (cy + 0.5) / 2 - 0.5 (docs/design.md 3).
// Raises InputError naming `image_path` for any other size.
PinholeCamera FordImageCamera(const PinholeCamera& intrinsics, int recorded_width, int recorded_height,
                              bool double_rows, const std::string& image_path);

}  // namespace pdlvo
