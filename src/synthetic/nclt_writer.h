#pragma once
// Writes synthetic frames in the layout of the NCLT dataset, so
// that the NCLT reader can be tested end to end on synthetic data.
//
// Layout (session e.g. "2012-01-08", k = 1..N, rig camera i -> Cam<i+1>):
//   <dir>/<session>/lb3/Cam<k>/<utime>.tiff
//   <dir>/<session>/velodyne_sync/<utime>.bin
//   <dir>/<session>/groundtruth_<session>.csv
//   <dir>/cam_params/K_cam<k>.csv
//   <dir>/cam_params/x_lb3_c<k>.csv
//   <dir>/cam_params/U2D_Cam<k>_<W>X<H>.txt      (W x H = raw image size)
//
// Conventions, precisely (so that a reader can invert them):
//
// * Body frame. The rig's body frame is written as NCLT's body frame (for NCLT
//   rigs it is: x forward, y right, z down). Nothing is re-oriented.
//
// * utime (microseconds, int64) = llround(timestamp * 1e6) + kUtimeBase, with
//   kUtimeBase = 1326031200000000 (2012-01-08 local midnight). The same utime
//   names every image and the scan of a frame and starts its ground-truth row;
//   utimes must strictly increase from frame to frame.
//
// * Images: 8-bit single-channel grayscale TIFF (OpenCV's encoder), intensities
//   rounded and saturated from the float 0..255 image. The raw image is the
//   upright rendered image rotated by 90 degrees with
//   cv::rotate(upright, raw, cv::ROTATE_90_COUNTERCLOCKWISE); the reader gets
//   the upright image back with cv::ROTATE_90_CLOCKWISE. With W_u x H_u the
//   upright size, the raw image is W_r x H_r = H_u x W_u and, for pixel
//   coordinates (u = column, v = row, integer = pixel centre, sub-pixel too):
//     raw -> upright:  u_up = H_r - 1 - v_raw,   v_up = u_raw
//     upright -> raw:  u_raw = v_up,             v_raw = W_u - 1 - u_up
//   A frame's empty image (camera without an image) writes no file.
//
// * Raw camera model: a pinhole camera (no distortion) with the standard
//   OpenCV frame of the raw image (x along u_raw, y along v_raw, z forward):
//     p_raw = R_raw_upright * p_upright,  X_r = Y_u,  Y_r = -X_u,  Z_r = Z_u,
//   R_upright_raw = Rz(+90 deg) = [0 -1 0; 1 0 0; 0 0 1], and intrinsics
//     fx_r = fy_u, fy_r = fx_u, cx_r = cy_u, cy_r = W_u - 1 - cx_u
//   (inverse: fx_u = fy_r, fy_u = fx_r, cx_u = H_r - 1 - cy_r, cy_u = cx_r).
//
// * K_cam<k>.csv: the raw camera's 3x3 matrix [fx 0 cx; 0 fy cy; 0 0 1], three
//   lines of three numbers separated by ", " (numpy.loadtxt(delimiter=',')).
//
// * x_lb3_c<k>.csv: one line "x, y, z, roll, pitch, yaw" (metres, DEGREES, SSC:
//   R = Rz(yaw) Ry(pitch) Rx(roll), see geometry/xyz_rpy_pose.h): the pose of RAW
//   camera k in the Ladybug3 frame,
//     T_lb3_c = T_body_lb3^-1 * T_body_cam_upright * R_upright_raw,
//   with T_body_lb3 = SSC(x_body_lb3), x_body_lb3 = [0.035, 0.002, -1.23,
//   -179.93, -0.23, 0.50] (NCLT's constant). A reader gets the upright camera
//   back with T_body_cam_upright = T_body_lb3 * T_lb3_c * R_upright_raw^-1, and
//   projects body points into the raw image as NCLT's project_vel_to_cam.py
//   does: K * (T_lb3_c^-1 * T_body_lb3^-1 * p_body).
//
// * U2D_Cam<k>_<W>X<H>.txt: the undistortion map of the raw image as NCLT ships
//   it (and as its undistort.py reads it): a header line
//   "width/cols = <W> , height/rows = <H>", then one line per undistorted pixel,
//   rows outer (v = 0..H-1), columns inner (u = 0..W-1), each "v u v_src u_src"
//   separated by single spaces: the distorted (raw) pixel to sample for
//   undistorted pixel (v, u); i.e. mapu[v, u] = u_src, mapv[v, u] = v_src for
//   cv::remap. Synthetic images have no distortion, so the map is the identity
//   ("v u v u", integers), W*H lines after the header.
//
// * velodyne_sync/<utime>.bin: the scan transformed into the body frame with
//   rig.T_body_lidar, as little-endian 8-byte records
//     uint16 x, uint16 y, uint16 z, uint8 intensity, uint8 laser_id,
//   metres = raw * 0.005 - 100, raw = round((metres + 100) / 0.005) (error at
//   most 2.5 mm per axis). Points with a non-finite coordinate or a coordinate
//   outside [-100, 100] m are dropped. intensity = round(255 * clamp(i, 0, 1))
//   of the float intensity in [0, 1]. laser_id = 0 for every point: the scan
//   carries no beam index (and with a body-frame LiDAR its elevation does not
//   tell the beam). Per-point times are not written (NCLT has none).
//
// * groundtruth_<session>.csv: no header, one line per frame
//   "utime,x,y,z,roll,pitch,yaw" of T_w_body (metres, RADIANS, SSC), as NCLT's
//   ground-truth files.
//
// Crash safety: the constructor writes every cam_params file; WriteFrame writes
// the frame's images and scan, then appends and flushes its ground-truth line.
// Nothing is buffered between frames, so there is no Finish().
//
// Errors: InputError naming the file or folder on any write failure, an image
// count or size that does not match the rig, or a non-increasing utime.
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include "camera/rig.h"
#include "io/frame.h"

namespace pdlvo::synthetic {

class NcltWriter {
 public:
  static constexpr std::int64_t kUtimeBase = 1326031200000000;
  static constexpr double kLidarScale = 0.005;    // metres per raw unit
  static constexpr double kLidarOffset = -100.0;  // metres at raw 0

  // Creates the folders, writes cam_params/ (K, x_lb3_c, U2D per camera) and
  // opens the ground-truth file (truncated).
  NcltWriter(const std::string& dir, const Rig& rig, const std::string& session);

  // Writes the frame's images and scan, then its ground-truth line.
  void WriteFrame(const Frame& frame, const Eigen::Isometry3d& T_w_body);

  // llround(timestamp * 1e6) + kUtimeBase.
  static std::int64_t Utime(double timestamp);
  // T_body_lb3 = SSC(x_body_lb3) (NCLT's constant).
  static Eigen::Isometry3d T_body_lb3();
  // Rz(+90 deg): p_upright = R_upright_raw * p_raw.
  static Eigen::Matrix3d R_upright_raw();
  // The raw (rotated) camera of an upright camera (formulas above).
  static PinholeCamera RawCamera(const PinholeCamera& upright);
  // Pose of the raw camera in the lb3 frame (formula above).
  static Eigen::Isometry3d T_lb3_raw(const RigCamera& camera);

  // Paths; camera is the rig index (0-based).
  std::string ImagePath(int camera, std::int64_t utime) const;
  std::string ScanPath(std::int64_t utime) const;
  std::string GroundTruthPath() const;
  std::string CamParamsDir() const;

 private:
  void WriteCamParams(int camera) const;
  void WriteScan(const LidarScan& scan, const std::string& path) const;

  std::string dir_;
  std::string session_;
  Rig rig_;
  std::ofstream ground_truth_;
  std::optional<std::int64_t> last_utime_;
};

}  // namespace pdlvo::synthetic
