#pragma once
// KITTI raw calibration files (calib_cam_to_cam.txt, calib_velo_to_cam.txt,
// calib_imu_to_velo.txt): one "key: value value ..." a line.
//
// Rectified cameras. KITTI publishes rectified images; for camera k
//   P_rect_0k = K_k [I | t_k]        (3x4, rectified camera 0 -> image k)
// i.e. every rectified camera has the orientation of rectified camera 0 and
// sits at -t_k from it (t_k = K_k^-1 * P_rect_0k(:, 3): mostly the stereo
// baseline along x, plus millimetres along y and z). A Velodyne point x
// projects into image k as the devkit does it,
//   u ~ P_rect_0k * R_rect_00 * [R | T] * x       (R_rect_00 padded to 4x4),
// which is the pinhole K_k after the rigid transform
//   T_camk_velo = [I | t_k] * [R_rect_00 | 0] * [R | T].
// Rotations are checked to be orthonormal but kept as written (not
// re-orthonormalised), so that the rig projects exactly as that formula; they
// are orthonormal to the 7 digits the files print (max |R R^T - I| = 4.6e-8
// for the product of the 2011_09_26 calibration).
// Pixel coordinates are OpenCV's (integer = pixel centre), as KITTI's devkit
// and its C++/Python tools use them.
#include <map>
#include <string>
#include <vector>

#include "camera/pinhole_camera.h"
#include "geometry/se3.h"

namespace pdlvo {

class KittiCalibFile {
 public:
  // Raises InputError naming the file when it is missing or a line has no ':'.
  explicit KittiCalibFile(const std::string& path);

  const std::string& path() const { return path_; }
  bool Has(const std::string& key) const { return values_.count(key) > 0; }
  // The key's `count` numbers; InputError naming the file and the key when the
  // key is missing, has another number of values or a value that is not a
  // finite number.
  std::vector<double> Numbers(const std::string& key, std::size_t count) const;

 private:
  std::string path_;
  std::map<std::string, std::string> values_;  // key -> the text after ':'
};

// [R | T] of a calib file with keys R (9, row-major) and T (3): calib_velo_to_cam
// gives T_cam0_velo, calib_imu_to_velo gives T_velo_imu.
Eigen::Isometry3d KittiRigidTransform(const KittiCalibFile& file);

struct KittiRectifiedCamera {
  PinholeCamera intrinsics;  // width, height from S_rect_0k (0 when the file has none)
  Eigen::Isometry3d T_cam_velo = Eigen::Isometry3d::Identity();
};

// Camera k (0..3) from P_rect_0k, R_rect_00, S_rect_0k of calib_cam_to_cam.txt
// and T_cam0_velo. Raises InputError naming the file and key on a missing key,
// a P_rect that is not K [I | t] with K upper-triangular without skew, or a
// rotation that is not one.
KittiRectifiedCamera ReadKittiRectifiedCamera(const KittiCalibFile& cam_to_cam, int k,
                                              const Eigen::Isometry3d& T_cam0_velo);

}  // namespace pdlvo
