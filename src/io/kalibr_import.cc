#include "io/kalibr_import.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "camera/undistortion.h"
#include "common/errors.h"
#include "common/yaml_util.h"

namespace pdlvo {
namespace {

// Kalibr writes 4x4 matrices as a list of 4 rows of 4 numbers.
Eigen::Isometry3d ReadTransform(const YAML::Node& node, const std::string& where) {
  std::vector<double> m;
  if (node.IsSequence() && node.size() == 4) {
    for (const YAML::Node& row : node) {
      if (!row.IsSequence() || row.size() != 4) break;
      for (const YAML::Node& v : row) m.push_back(v.as<double>());
    }
  }
  if (m.size() != 16) throw InputError(where + ": expected 4 rows of 4 numbers");
  return RigidTransformFromRowMajor(m, where);
}

// One camN entry; sets *T_cn_cnm1 for n > 0.
RigCamera ReadKalibrCamera(const YAML::Node& node, const std::string& name, bool first, const std::string& path,
                           Eigen::Isometry3d* T_cn_cnm1) {
  const std::string where = path + ": " + name;
  StrictYamlMap map(node, where);
  const std::string model = map.GetString("camera_model");
  if (model != "pinhole") map.Fail("camera_model", "is '" + model + "'; only 'pinhole' is supported");
  const std::vector<double> k = map.GetDoubles("intrinsics", 4);
  const std::vector<double> resolution = map.GetDoubles("resolution", 2);
  const std::string distortion_model = map.GetString("distortion_model");
  const std::vector<double> coefficients = map.GetDoubles("distortion_coeffs");
  if (first) {
    if (map.Has("T_cn_cnm1")) map.Fail("T_cn_cnm1", "must not be given for the first camera");
  } else {
    *T_cn_cnm1 = ReadTransform(map.GetNode("T_cn_cnm1"), where + ": T_cn_cnm1");
  }
  for (const char* unused : {"T_cam_imu", "cam_overlaps", "rostopic", "timeshift_cam_imu"})
    if (map.Has(unused)) map.GetNode(unused);
  map.RejectUnknownKeys();

  RigCamera cam;
  cam.name = name;
  const int width = static_cast<int>(resolution[0]), height = static_cast<int>(resolution[1]);
  if (width != resolution[0] || height != resolution[1] || width < 2 || height < 2)
    map.Fail("resolution", "must be two integers of at least 2");
  if (k[0] <= 0 || k[1] <= 0) map.Fail("intrinsics", "focal lengths must be positive");
  if (distortion_model == "none") {
    if (std::any_of(coefficients.begin(), coefficients.end(), [](double c) { return c != 0.0; }))
      map.Fail("distortion_coeffs", "must be zero for distortion_model 'none'");
    cam.intrinsics = PinholeCamera{width, height, k[0], k[1], k[2], k[3]};
    return cam;
  }
  LensDistortion d;
  d.model = ParseDistortionModel(distortion_model, where + ": distortion_model");
  if (coefficients.size() != 4) map.Fail("distortion_coeffs", "must hold 4 numbers");
  std::copy(coefficients.begin(), coefficients.end(), d.coefficients.begin());
  d.fx = k[0];
  d.fy = k[1];
  d.cx = k[2];
  d.cy = k[3];
  cam.intrinsics = UndistortedPinhole(width, height, d);
  cam.distortion = d;
  return cam;
}

Rig ImportKalibrNodes(const std::string& path, const KalibrImportOptions& options) {
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap() || root.size() == 0) throw FileError(path, "expected a map of cameras cam0, cam1, ...");
  StrictYamlMap map(root, path);
  Rig rig;
  rig.description = options.description;
  rig.T_body_lidar = options.T_body_cam0 * options.T_cam0_lidar;
  const Eigen::Isometry3d T_cam0_body = options.T_body_cam0.inverse();
  Eigen::Isometry3d T_cn_cam0 = Eigen::Isometry3d::Identity();
  for (int n = 0; map.Has("cam" + std::to_string(n)); ++n) {
    const std::string name = "cam" + std::to_string(n);
    Eigen::Isometry3d T_cn_cnm1 = Eigen::Isometry3d::Identity();
    RigCamera cam = ReadKalibrCamera(map.GetNode(name), name, n == 0, path, &T_cn_cnm1);
    T_cn_cam0 = T_cn_cnm1 * T_cn_cam0;  // T_cn_c0 = T_cn_cnm1 * T_cnm1_c0
    cam.T_cam_body = T_cn_cam0 * T_cam0_body;
    rig.cameras.push_back(std::move(cam));
  }
  if (rig.cameras.empty()) throw FileError(path, "no camera 'cam0'");
  map.RejectUnknownKeys();  // e.g. cam3 without cam2
  return rig;
}

}  // namespace

Rig ImportKalibrCamchain(const std::string& path, const KalibrImportOptions& options) {
  try {
    return ImportKalibrNodes(path, options);
  } catch (const YAML::Exception& e) {
    throw FileError(path, std::string("malformed camchain: ") + e.what());
  }
}

}  // namespace pdlvo
