// Imports a camera-rig calibration into pdlvo's rig.yaml.
#include <gflags/gflags.h>

#include <iostream>

#include "core/errors.h"
#include "core/ncamera_import.h"
#include "core/rig.h"
#include "tool_common.h"

DEFINE_string(ncamera, "", "Input: an ethz-asl ncamera YAML file (pinhole cameras with T_B_C).");
DEFINE_string(cameras, "", "Comma-separated indices of the file's cameras to keep, in rig order "
                           "(default: all). For the NCLT Ladybug3: 1,2,3,4,5.");
DEFINE_string(name_prefix, "cam", "Rig camera names are this prefix + the file's camera index.");
DEFINE_string(T_body_lidar, "", "16 comma-separated numbers, row-major 4x4 LiDAR -> body "
                                "(default: identity, right for NCLT whose scans are in the body frame).");
DEFINE_string(description, "", "Free text stored in the rig file (e.g. what the body frame is).");
DEFINE_string(out, "", "Output rig.yaml.");

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(&argc, &argv,
                           "pdlvo_import_rig --ncamera=FILE [--cameras=1,2,3,4,5] --out=rig.yaml\n"
                           "Converts a camera-rig calibration into pdlvo's rig.yaml (DESIGN.md 5.1).",
                           __FILE__);
  return pdlvo::tools::RunTool("pdlvo_import_rig", [] {
    if (FLAGS_ncamera.empty()) throw pdlvo::InputError("--ncamera is required (see --help)");
    if (FLAGS_out.empty()) throw pdlvo::InputError("--out is required (see --help)");
    pdlvo::NCameraImportOptions options;
    if (!FLAGS_cameras.empty()) options.camera_indices = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
    options.name_prefix = FLAGS_name_prefix;
    options.description = FLAGS_description;
    if (!FLAGS_T_body_lidar.empty()) {
      options.T_body_lidar = pdlvo::RigidTransformFromRowMajor(
          pdlvo::tools::ParseDoubleList(FLAGS_T_body_lidar, "T_body_lidar"), "--T_body_lidar");
    }
    const pdlvo::Rig rig = pdlvo::ImportNCameraYaml(FLAGS_ncamera, options);
    pdlvo::WriteRigYaml(rig, FLAGS_out);
    std::cout << "wrote " << FLAGS_out << " (" << rig.num_cameras() << " cameras)\n";
    return 0;
  });
}
