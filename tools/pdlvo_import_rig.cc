// Imports a camera-rig calibration (ethz-asl ncamera or Kalibr camchain) into
// pdlvo's rig.yaml.
#include <gflags/gflags.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "camera/rig.h"
#include "common/errors.h"
#include "common/parse_number.h"
#include "io/kalibr_import.h"
#include "io/ncamera_import.h"
#include "tool_common.h"

DEFINE_string(ncamera, "", "Input: an ethz-asl ncamera YAML file (pinhole cameras with T_B_C).");
DEFINE_string(kalibr, "", "Input: a Kalibr camchain.yaml (pinhole cameras, radtan or equidistant distortion,\n"
                          "T_cn_cnm1 chain). The rig gets undistorted pinhole intrinsics (all pixels valid) and\n"
                          "the distortion, with which readers undistort the images.");
DEFINE_string(cameras, "", "--ncamera: comma-separated indices of the file's cameras to keep, in rig order "
                           "(default: all). For the NCLT Ladybug3: 1,2,3,4,5.");
DEFINE_string(name_prefix, "cam", "--ncamera: rig camera names are this prefix + the file's camera index.");
DEFINE_string(T_body_lidar, "", "--ncamera: 16 comma-separated numbers, row-major 4x4 LiDAR -> body "
                                "(default: identity, right for NCLT whose scans are in the body frame).");
DEFINE_string(T_cam0_lidar, "", "--kalibr: LiDAR -> cam0, row-major 4x4: 16 numbers (commas or blanks), or a\n"
                                "file holding them (default: identity).");
DEFINE_string(T_body_cam0, "", "--kalibr: cam0 -> body, the same forms (default: identity, the body is cam0).");
DEFINE_string(description, "", "Free text stored in the rig file (e.g. what the body frame is).");
DEFINE_string(out, "", "Output rig.yaml.");

namespace {

// 16 numbers given inline, or the path of a file holding them.
Eigen::Isometry3d TransformFlag(const std::string& value, const std::string& flag) {
  std::string text = value;
  std::string where = "--" + flag;
  if (std::filesystem::is_regular_file(value)) {
    std::ifstream file(value);
    std::stringstream content;
    content << file.rdbuf();
    text = content.str();
    where = value + " (--" + flag + ")";
  }
  for (char& c : text)
    if (c == ',' || c == '\n' || c == '\t' || c == '\r') c = ' ';
  std::istringstream in(text);
  std::vector<double> numbers;
  std::string token;
  while (in >> token) {
    const std::optional<double> v = pdlvo::ParseFiniteNumber(token);
    if (!v) throw pdlvo::InputError(where + ": '" + token + "' is not a finite number (expected 16 numbers, or a file)");
    numbers.push_back(*v);
  }
  return pdlvo::RigidTransformFromRowMajor(numbers, where);
}

pdlvo::Rig ImportNCamera() {
  pdlvo::NCameraImportOptions options;
  if (!FLAGS_cameras.empty()) options.camera_indices = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
  options.name_prefix = FLAGS_name_prefix;
  options.description = FLAGS_description;
  if (!FLAGS_T_body_lidar.empty()) {
    options.T_body_lidar = pdlvo::RigidTransformFromRowMajor(
        pdlvo::tools::ParseDoubleList(FLAGS_T_body_lidar, "T_body_lidar"), "--T_body_lidar");
  }
  return pdlvo::ImportNCameraYaml(FLAGS_ncamera, options);
}

pdlvo::Rig ImportKalibr() {
  if (!FLAGS_cameras.empty() || !FLAGS_T_body_lidar.empty())
    throw pdlvo::InputError("--cameras and --T_body_lidar belong to --ncamera; with --kalibr use --T_cam0_lidar");
  pdlvo::KalibrImportOptions options;
  options.description = FLAGS_description;
  if (!FLAGS_T_cam0_lidar.empty()) options.T_cam0_lidar = TransformFlag(FLAGS_T_cam0_lidar, "T_cam0_lidar");
  if (!FLAGS_T_body_cam0.empty()) options.T_body_cam0 = TransformFlag(FLAGS_T_body_cam0, "T_body_cam0");
  return pdlvo::ImportKalibrCamchain(FLAGS_kalibr, options);
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(&argc, &argv,
                           "pdlvo_import_rig --ncamera=FILE [--cameras=1,2,3,4,5] [--T_body_lidar=16 numbers] --out=rig.yaml\n"
                           "pdlvo_import_rig --kalibr=camchain.yaml [--T_cam0_lidar=FILE|\"16 numbers\"] "
                           "[--T_body_cam0=...] --out=rig.yaml\n"
                           "Converts a camera-rig calibration into pdlvo's rig.yaml (docs/design.md 5).",
                           __FILE__);
  return pdlvo::tools::RunTool("pdlvo_import_rig", [] {
    if (FLAGS_ncamera.empty() == FLAGS_kalibr.empty())
      throw pdlvo::InputError("give exactly one of --ncamera and --kalibr (see --help)");
    if (FLAGS_out.empty()) throw pdlvo::InputError("--out is required (see --help)");
    if (!FLAGS_ncamera.empty() && (!FLAGS_T_cam0_lidar.empty() || !FLAGS_T_body_cam0.empty()))
      throw pdlvo::InputError("--T_cam0_lidar and --T_body_cam0 belong to --kalibr; with --ncamera use --T_body_lidar");
    const pdlvo::Rig rig = FLAGS_kalibr.empty() ? ImportNCamera() : ImportKalibr();
    pdlvo::WriteRigYaml(rig, FLAGS_out);
    std::cout << "wrote " << FLAGS_out << " (" << rig.num_cameras() << " cameras)\n";
    return 0;
  });
}
