#pragma once
// NCLT's Ladybug3 calibration files and the image geometry the NCLT reader
// produces from the raw images.
//
// Raw camera k: NCLT's images lb3/Cam<k>/<utime>.tiff (1616 x 1232, the scene
// rotated by 90 degrees, distorted). Its files, in the calibration folder:
//   U2D_Cam<k>_<W>X<H>.txt  undistortion map: a header "width/cols = W , height/rows = H",
//                           then per undistorted pixel "v u v_src u_src": the raw pixel
//                           to sample (mapv, mapu of cv::remap), as NCLT's undistort.py reads it
//   K_cam<k>.csv            3x3 pinhole matrix of the undistorted raw image
//   x_lb3_c<k>.csv          "x, y, z, roll, pitch, yaw" (m, degrees, SSC: R = Rz Ry Rx):
//                           the pose T_lb3_c of the raw camera in the Ladybug3 frame
// and x_body_lb3 = [0.035, 0.002, -1.23, -179.93, -0.23, 0.50], NCLT's constant.
//
// The reader's image of camera k is: undistort (bilinear), optionally halve by
// 2x2 averaging (docs/design.md 3 pyramid convention), optionally rotate upright
// (cv::ROTATE_90_CLOCKWISE), which is how data/rigs/nclt_ladybug3_ds2.yaml
// (616 x 808) sees the cameras. For the rotation, with W_r x H_r the size of
// the image before it:
//   u_up = H_r - 1 - v_raw,  v_up = u_raw;   fx_up = fy_r, fy_up = fx_r,
//   cx_up = H_r - 1 - cy_r,  cy_up = cx_r;   T_body_cam_up = T_body_cam_raw * R_upright_raw^-1,
//   R_upright_raw = Rz(+90 deg) (camera axes: x_raw = y_up, y_raw = -x_up).
// These are the inverse of the formulas in synthetic/nclt_writer.h.
#include <opencv2/core.hpp>
#include <string>

#include "camera/pinhole_camera.h"
#include "geometry/se3.h"
#include "image/image.h"

namespace pdlvo {

struct NcltUndistortionMap {
  cv::Mat1f map_u, map_v;  // raw image size: for undistorted pixel (v, u), the raw pixel (map_v, map_u)
};

// Raises InputError naming the file and line on a malformed header or line, a
// pixel outside the header's size, a pixel given twice or missing, or a
// non-finite source.
NcltUndistortionMap ReadNcltUndistortionMap(const std::string& path);

// "U2D_Cam<k>_*.txt" in `calib_dir`; InputError when there is none or more than one.
std::string FindNcltUndistortionMap(const std::string& calib_dir, int k);

// K_cam<k>.csv as a pinhole of the given size; InputError naming the file
// unless it is 3 rows of 3 numbers [fx 0 cx; 0 fy cy; 0 0 1], fx, fy > 0.
PinholeCamera ReadNcltIntrinsics(const std::string& path, int width, int height);

// x_lb3_c<k>.csv as T_lb3_c; InputError naming the file unless it holds 6 finite numbers.
Eigen::Isometry3d ReadNcltCameraPose(const std::string& path);

// T_body_lb3 = SSC(x_body_lb3).
Eigen::Isometry3d NcltBodyFromLadybug();

// Rz(+90 deg): p_upright = R_upright_raw * p_raw.
Eigen::Matrix3d NcltUprightFromRaw();

// Undistorted raw camera -> the reader's camera (downscale 1 or 2, upright or not).
PinholeCamera NcltOutputCamera(const PinholeCamera& undistorted, int downscale, bool upright);
Eigen::Isometry3d NcltOutputExtrinsic(const Eigen::Isometry3d& T_body_cam_raw, bool upright);

// Raw image -> the reader's image: undistort, downscale, rotate.
ImageF NcltOutputImage(const ImageF& raw, const NcltUndistortionMap& map, int downscale, bool upright);

// The reader's validity mask: a pixel is valid when the undistortion samples
// it from inside the raw image (and, after halving, all four children are);
// empty when every pixel is valid.
cv::Mat1b NcltOutputMask(const NcltUndistortionMap& map, int downscale, bool upright);

}  // namespace pdlvo
