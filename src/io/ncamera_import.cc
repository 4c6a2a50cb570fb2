#include "io/ncamera_import.h"

#include <yaml-cpp/yaml.h>

#include "common/errors.h"
#include "common/yaml_util.h"

namespace pdlvo {
namespace {

Rig ImportNCameraNodes(const std::string& path, const NCameraImportOptions& options);

// An ncamera matrix: {rows: R, cols: C, data: [R*C numbers, row-major]}.
std::vector<double> ReadMatrix(const YAML::Node& node, int rows, int cols, const std::string& where) {
  if (!node || !node.IsMap()) throw InputError(where + ": missing matrix");
  StrictYamlMap map(node, where);
  if (map.GetInt("rows") != rows || map.GetInt("cols") != cols)
    throw InputError(where + ": expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
  std::vector<double> data = map.GetDoubles("data", rows * cols);
  map.RejectUnknownKeys();
  return data;
}

RigCamera ReadNCamera(const YAML::Node& entry, int index, const std::string& path) {
  const std::string where = path + ": cameras[" + std::to_string(index) + "]";
  if (!entry.IsMap() || !entry["camera"] || !entry["camera"].IsMap())
    throw InputError(where + ": missing 'camera' map");
  const YAML::Node cam = entry["camera"];
  const std::string type = cam["type"] ? cam["type"].as<std::string>() : "";
  if (type != "pinhole") throw InputError(where + ": camera type '" + type + "' is not supported (pinhole only)");
  if (const YAML::Node distortion = cam["distortion"]) {
    // Only an explicitly all-zero distortion is acceptable: these images must be undistorted.
    const YAML::Node params = distortion.IsMap() ? distortion["parameters"] : YAML::Node();
    const YAML::Node data = params && params.IsMap() ? params["data"] : YAML::Node();
    if (!data || !data.IsSequence()) throw InputError(where + ": distortion without parameter data");
    for (const YAML::Node& v : data) {
      if (v.as<double>() != 0.0) throw InputError(where + ": non-zero distortion is not supported");
    }
  }
  RigCamera out;
  try {
    out.intrinsics.width = cam["image_width"].as<int>();
    out.intrinsics.height = cam["image_height"].as<int>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": missing or bad image_width/image_height");
  }
  const std::vector<double> k = ReadMatrix(cam["intrinsics"], 4, 1, where + ": intrinsics");
  out.intrinsics.fx = k[0];
  out.intrinsics.fy = k[1];
  out.intrinsics.cx = k[2];
  out.intrinsics.cy = k[3];
  if (out.intrinsics.width < 2 || out.intrinsics.height < 2 || k[0] <= 0 || k[1] <= 0)
    throw InputError(where + ": image smaller than 2x2 or non-positive focal length");
  const Eigen::Isometry3d T_body_cam =
      RigidTransformFromRowMajor(ReadMatrix(entry["T_B_C"], 4, 4, where + ": T_B_C"), where + ": T_B_C");
  out.T_cam_body = T_body_cam.inverse();
  return out;
}

}  // namespace

Rig ImportNCameraYaml(const std::string& path, const NCameraImportOptions& options) {
  try {
    return ImportNCameraNodes(path, options);
  } catch (const YAML::Exception& e) {
    throw FileError(path, std::string("malformed ncamera file: ") + e.what());
  }
}

namespace {

Rig ImportNCameraNodes(const std::string& path, const NCameraImportOptions& options) {
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap()) throw FileError(path, "not an ncamera file (expected a map with 'cameras')");
  const YAML::Node cameras = root["cameras"];
  if (!cameras || !cameras.IsSequence() || cameras.size() == 0)
    throw FileError(path, "no 'cameras' list");
  std::vector<int> indices = options.camera_indices;
  if (indices.empty()) {
    for (std::size_t i = 0; i < cameras.size(); ++i) indices.push_back(static_cast<int>(i));
  }
  Rig rig;
  rig.T_body_lidar = options.T_body_lidar;
  rig.description = options.description;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const int index = indices[k];
    for (std::size_t j = 0; j < k; ++j) {
      if (indices[j] == index) throw FileError(path, "camera index " + std::to_string(index) + " is listed twice");
    }
    if (index < 0 || index >= static_cast<int>(cameras.size()))
      throw FileError(path, "camera index " + std::to_string(index) + " does not exist (the file has " +
                                std::to_string(cameras.size()) + ")");
    RigCamera cam = ReadNCamera(cameras[index], index, path);
    cam.name = options.name_prefix + std::to_string(index);
    rig.cameras.push_back(std::move(cam));
  }
  return rig;
}

}  // namespace

}  // namespace pdlvo
