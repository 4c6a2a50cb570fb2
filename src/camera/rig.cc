#include "camera/rig.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "common/errors.h"
#include "common/read_file.h"
#include "common/yaml_util.h"

namespace pdlvo {
namespace {

constexpr double kRotationTolerance = 1e-5;

Rig ReadRigYamlNodes(const YAML::Node& root, const std::string& path, const std::filesystem::path& folder);

std::vector<double> ToRowMajor(const Eigen::Isometry3d& T) {
  std::vector<double> m(16);
  const Eigen::Matrix4d& M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[4 * r + c] = M(r, c);
  return m;
}

LensDistortion ReadDistortion(const YAML::Node& node, const std::string& where) {
  StrictYamlMap map(node, where);
  LensDistortion d;
  d.model = ParseDistortionModel(map.GetString("model"), where + ": model");
  const std::vector<double> k = map.GetDoubles("coefficients", 4);
  std::copy(k.begin(), k.end(), d.coefficients.begin());
  d.fx = map.GetDouble("fx");
  d.fy = map.GetDouble("fy");
  d.cx = map.GetDouble("cx");
  d.cy = map.GetDouble("cy");
  map.RejectUnknownKeys();
  if (d.fx <= 0 || d.fy <= 0) throw InputError(where + ": fx and fy must be positive");
  return d;
}

RigCamera ReadCamera(const YAML::Node& node, const std::string& where, const std::filesystem::path& folder) {
  StrictYamlMap map(node, where);
  RigCamera cam;
  cam.name = map.GetString("name");
  PinholeCamera& K = cam.intrinsics;
  K.width = map.GetInt("width");
  K.height = map.GetInt("height");
  K.fx = map.GetDouble("fx");
  K.fy = map.GetDouble("fy");
  K.cx = map.GetDouble("cx");
  K.cy = map.GetDouble("cy");
  if (K.width < 2 || K.height < 2) throw InputError(where + ": width and height must be at least 2 pixels");
  if (K.fx <= 0 || K.fy <= 0) throw InputError(where + ": fx and fy must be positive");
  const Eigen::Isometry3d T_body_cam =
      RigidTransformFromRowMajor(map.GetDoubles("T_body_cam", 16), where + ": T_body_cam");
  cam.T_cam_body = T_body_cam.inverse();
  cam.mask_file = map.GetString("mask", "");
  cam.time_offset_s = map.GetDoubleInRange("time_offset_s", 0.0, -1.0, 1.0);
  if (map.Has("distortion")) cam.distortion = ReadDistortion(map.GetNode("distortion"), where + ": distortion");
  map.RejectUnknownKeys();
  if (!cam.mask_file.empty()) {
    const std::string mask_path = (folder / cam.mask_file).string();
    if (!std::filesystem::exists(mask_path)) throw FileError(mask_path, "mask file does not exist (named by " + where + ")");
    if (!std::filesystem::is_regular_file(mask_path))
      throw FileError(mask_path, "mask is not a regular file (named by " + where + ")");
    cam.mask = cv::imread(mask_path, cv::IMREAD_GRAYSCALE);
    if (cam.mask.empty()) throw FileError(mask_path, "cannot decode mask image (named by " + where + ")");
    if (cam.mask.cols != K.width || cam.mask.rows != K.height) {
      std::ostringstream msg;
      msg << "mask is " << cam.mask.cols << "x" << cam.mask.rows << ", camera '" << cam.name << "' is "
          << K.width << "x" << K.height << " (named by " << where << ")";
      throw FileError(mask_path, msg.str());
    }
  }
  return cam;
}

}  // namespace

LensDistortion::Model ParseDistortionModel(const std::string& name, const std::string& where) {
  if (name == "radtan") return LensDistortion::Model::kRadtan;
  if (name == "equidistant") return LensDistortion::Model::kEquidistant;
  throw InputError(where + ": distortion model must be 'radtan' or 'equidistant', got '" + name + "'");
}

std::string DistortionModelName(LensDistortion::Model model) {
  return model == LensDistortion::Model::kRadtan ? "radtan" : "equidistant";
}

std::vector<Eigen::Isometry3d> CaptureExtrinsics(const Rig& rig, const Vector6d& twist_body) {
  std::vector<Eigen::Isometry3d> out;
  out.reserve(rig.cameras.size());
  for (const RigCamera& cam : rig.cameras) {
    if (cam.time_offset_s == 0.0) {
      out.push_back(cam.T_cam_body);
    } else {
      out.push_back(cam.T_cam_body * SE3Exp(-cam.time_offset_s * twist_body));
    }
  }
  return out;
}

double CaptureMidpoint(const Rig& rig) {
  if (rig.cameras.empty()) return 0.0;
  const auto [earliest, latest] = std::minmax_element(
      rig.cameras.begin(), rig.cameras.end(),
      [](const RigCamera& a, const RigCamera& b) { return a.time_offset_s < b.time_offset_s; });
  return 0.5 * (earliest->time_offset_s + latest->time_offset_s);
}

Rig WithTimeOffsetsFrom(const Rig& rig, double time) {
  Rig out = rig;
  for (RigCamera& camera : out.cameras) camera.time_offset_s -= time;
  return out;
}

Eigen::Isometry3d EstimatedToFrameTime(double estimation_time, const Vector6d& twist_body) {
  if (estimation_time == 0.0) return Eigen::Isometry3d::Identity();
  return SE3Exp(-estimation_time * twist_body);
}

Eigen::Isometry3d RigidTransformFromRowMajor(const std::vector<double>& m, const std::string& where) {
  if (m.size() != 16) throw InputError(where + ": expected 16 numbers");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[4 * r + c];
  if (!M.allFinite()) throw InputError(where + ": not finite");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    throw InputError(where + ": last row must be 0 0 0 1");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double orthonormality = (R * R.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (R.determinant() < 0.0) throw InputError(where + ": rotation is a reflection (det < 0)");
  if (orthonormality > kRotationTolerance) {
    std::ostringstream msg;
    msg << where << ": rotation is not orthonormal (|R R^T - I| = " << orthonormality << ")";
    throw InputError(msg.str());
  }
  return MakeIsometry(R, M.topRightCorner<3, 1>());
}

Rig ReadRigYaml(const std::string& path) {
  return ParseRigYaml(ReadFileBytes(path), path, std::filesystem::path(path).parent_path().string());
}

Rig ParseRigYaml(const std::string& text, const std::string& path, const std::string& folder) {
  try {
    return ReadRigYamlNodes(ParseYamlText(text, path), path, folder);
  } catch (const YAML::Exception& e) {
    throw FileError(path, std::string("malformed rig file: ") + e.what());
  }
}

namespace {

Rig ReadRigYamlNodes(const YAML::Node& root, const std::string& path, const std::filesystem::path& folder) {
  StrictYamlMap map(root, path);
  Rig rig;
  const YAML::Node cameras = map.GetNode("cameras");
  if (!cameras.IsSequence() || cameras.size() == 0)
    throw FileError(path, "'cameras' must be a non-empty list");
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    rig.cameras.push_back(ReadCamera(cameras[i], path + ": cameras[" + std::to_string(i) + "]", folder));
  }
  StrictYamlMap lidar(map.GetNode("lidar"), path + ": lidar");
  rig.T_body_lidar = RigidTransformFromRowMajor(lidar.GetDoubles("T_body_lidar", 16), path + ": lidar: T_body_lidar");
  lidar.RejectUnknownKeys();
  rig.description = map.GetString("description", "");
  map.RejectUnknownKeys();
  for (int i = 0; i < rig.num_cameras(); ++i)
    for (int j = 0; j < i; ++j)
      if (rig.cameras[i].name == rig.cameras[j].name)
        throw FileError(path, "two cameras are named '" + rig.cameras[i].name + "'");
  return rig;
}

}  // namespace

void WriteRigYaml(const Rig& rig, const std::string& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  if (!rig.description.empty()) out << YAML::Key << "description" << YAML::Value << rig.description;
  out << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const RigCamera& cam : rig.cameras) {
    const PinholeCamera& K = cam.intrinsics;
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << cam.name;
    out << YAML::Key << "width" << YAML::Value << K.width;
    out << YAML::Key << "height" << YAML::Value << K.height;
    out << YAML::Key << "fx" << YAML::Value << K.fx;
    out << YAML::Key << "fy" << YAML::Value << K.fy;
    out << YAML::Key << "cx" << YAML::Value << K.cx;
    out << YAML::Key << "cy" << YAML::Value << K.cy;
    out << YAML::Key << "T_body_cam" << YAML::Value << YAML::Flow << ToRowMajor(cam.T_cam_body.inverse());
    if (!cam.mask_file.empty()) out << YAML::Key << "mask" << YAML::Value << cam.mask_file;
    if (cam.time_offset_s != 0.0) out << YAML::Key << "time_offset_s" << YAML::Value << cam.time_offset_s;
    if (const std::optional<LensDistortion>& d = cam.distortion) {
      out << YAML::Key << "distortion" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "model" << YAML::Value << DistortionModelName(d->model);
      out << YAML::Key << "coefficients" << YAML::Value << YAML::Flow
          << std::vector<double>(d->coefficients.begin(), d->coefficients.end());
      out << YAML::Key << "fx" << YAML::Value << d->fx;
      out << YAML::Key << "fy" << YAML::Value << d->fy;
      out << YAML::Key << "cx" << YAML::Value << d->cx;
      out << YAML::Key << "cy" << YAML::Value << d->cy;
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "lidar" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "T_body_lidar" << YAML::Value << YAML::Flow << ToRowMajor(rig.T_body_lidar);
  out << YAML::EndMap;
  out << YAML::EndMap;
  std::ofstream file(path);
  if (!file) throw FileError(path, "cannot open for writing");
  file << out.c_str() << "\n";
  if (!file) throw FileError(path, "write failed");
}

}  // namespace pdlvo
