#include "io/kitti_calibration.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/parse_number.h"

namespace pdlvo {
namespace {

// The files print 7 significant digits; a matrix further from a rotation is
// not a rotation matrix written out, but a wrong one.
constexpr double kRotationTolerance = 1e-5;

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

Eigen::Matrix3d RowMajor3x3(const std::vector<double>& v, std::size_t first = 0) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = v[first + 3 * r + c];
  return M;
}

void CheckRotation(const Eigen::Matrix3d& R, const std::string& path, const std::string& key) {
  const double error = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (R.determinant() <= 0.0 || error > kRotationTolerance) {
    char text[128];
    std::snprintf(text, sizeof text, "'%s' is not a rotation (max |R R^T - I| = %.3g, det = %.6f)", key.c_str(), error,
                  R.determinant());
    throw FileError(path, text);
  }
}

// A rigid transform whose rotation is kept exactly as given (no
// re-orthonormalisation; see the header).
Eigen::Isometry3d AsWritten(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

}  // namespace

KittiCalibFile::KittiCalibFile(const std::string& path) : path_(path) {
  std::ifstream in(path);
  if (!in)
    throw FileError(path,
                    std::filesystem::exists(path) ? "cannot open calibration file" : "calibration file does not exist");
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (Trim(line).empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      throw FileError(path, "line " + std::to_string(number) + ": expected 'key: values', got '" + Trim(line) + "'");
    values_[Trim(line.substr(0, colon))] = line.substr(colon + 1);
  }
}

std::vector<double> KittiCalibFile::Numbers(const std::string& key, std::size_t count) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw FileError(path_, "no '" + key + "'");
  std::istringstream in(it->second);
  std::vector<double> numbers;
  for (std::string token; in >> token;) {
    const std::optional<double> value = ParseFiniteNumber(token);
    if (!value) throw FileError(path_, "'" + key + "': '" + token + "' is not a finite number");
    numbers.push_back(*value);
  }
  if (numbers.size() != count)
    throw FileError(
        path_, "'" + key + "' has " + std::to_string(numbers.size()) + " numbers, expected " + std::to_string(count));
  return numbers;
}

Eigen::Isometry3d KittiRigidTransform(const KittiCalibFile& file) {
  const Eigen::Matrix3d R = RowMajor3x3(file.Numbers("R", 9));
  CheckRotation(R, file.path(), "R");
  const std::vector<double> T = file.Numbers("T", 3);
  return AsWritten(R, Eigen::Vector3d(T[0], T[1], T[2]));
}

KittiRectifiedCamera ReadKittiRectifiedCamera(const KittiCalibFile& cam_to_cam, int k,
                                              const Eigen::Isometry3d& T_cam0_velo) {
  const std::string suffix = "0" + std::to_string(k);
  const std::string p_key = "P_rect_" + suffix;
  const std::vector<double> p = cam_to_cam.Numbers(p_key, 12);
  Eigen::Matrix<double, 3, 4> P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) P(r, c) = p[4 * r + c];
  const Eigen::Matrix3d K = P.leftCols<3>();
  if (K(0, 1) != 0.0 || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0 || K(0, 0) <= 0.0 ||
      K(1, 1) <= 0.0)
    throw FileError(cam_to_cam.path(), "'" + p_key + "' is not [K | K t] with K = [fx 0 cx; 0 fy cy; 0 0 1]");

  KittiRectifiedCamera camera;
  PinholeCamera& intrinsics = camera.intrinsics;
  intrinsics.fx = K(0, 0);
  intrinsics.fy = K(1, 1);
  intrinsics.cx = K(0, 2);
  intrinsics.cy = K(1, 2);
  const std::string s_key = "S_rect_" + suffix;
  if (cam_to_cam.Has(s_key)) {
    const std::vector<double> size = cam_to_cam.Numbers(s_key, 2);
    if (size[0] < 2 || size[1] < 2 || size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]))
      throw FileError(cam_to_cam.path(), "'" + s_key + "' is not a size in whole pixels");
    intrinsics.width = static_cast<int>(size[0]);
    intrinsics.height = static_cast<int>(size[1]);
  }

  const Eigen::Matrix3d R_rect = RowMajor3x3(cam_to_cam.Numbers("R_rect_00", 9));
  CheckRotation(R_rect, cam_to_cam.path(), "R_rect_00");
  const Eigen::Vector3d t_k = K.inverse() * P.col(3);
  camera.T_cam_velo =
      AsWritten(Eigen::Matrix3d::Identity(), t_k) * AsWritten(R_rect, Eigen::Vector3d::Zero()) * T_cam0_velo;
  return camera;
}

}  // namespace pdlvo
