// The parsers' contract, checked on the inputs of the fuzz targets (fuzz/):
// every seed of fuzz/corpus/<target>/ is a valid file, and every input kept in
// test/data/fuzz_regressions/<target>/ (inputs that once crashed a parser) is
// either parsed or rejected with InputError, never anything else.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "camera/rig.h"
#include "common/errors.h"
#include "common/read_file.h"
#include "io/kitti_raw_reader.h"
#include "io/nclt_reader.h"
#include "io/sequence.h"
#include "io/trajectory_io.h"
#include "lidar/lidar_scan_io.h"
#include "odometry/odometry_config.h"
#include "synthetic/scenario.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;

struct FuzzTarget {
  std::string name;  // fuzz/<name>.cc
  std::function<void(const std::string& bytes)> parse;
};

// The same calls as the fuzz targets make.
std::vector<FuzzTarget> FuzzTargets() {
  const std::string scenario_dir = std::string(PDLVO_DATA_DIR) + "/scenarios";
  return {
      {"fuzz_rig_yaml", [](const std::string& b) { ParseRigYaml(b, "rig.yaml", "/nonexistent"); }},
      {"fuzz_scenario_yaml",
       [scenario_dir](const std::string& b) { synthetic::ParseScenarioYaml(b, "scenario.yaml", scenario_dir); }},
      {"fuzz_frames_csv", [](const std::string& b) { ParseFramesCsv(b, "frames.csv"); }},
      {"fuzz_pcd", [](const std::string& b) { ParsePcdScan(b, "scan.pcd"); }},
      {"fuzz_kitti_velodyne_bin", [](const std::string& b) { ParseKittiVelodyneBin(b, "scan.bin"); }},
      {"fuzz_nclt_velodyne_sync", [](const std::string& b) { ParseNcltVelodyneSync(b, "scan.bin"); }},
      {"fuzz_tum_trajectory", [](const std::string& b) { ParseTumTrajectory(b, "trajectory.tum"); }},
      {"fuzz_kitti_trajectory", [](const std::string& b) { ParseKittiTrajectory(b, "trajectory.txt"); }},
      {"fuzz_odometry_config", [](const std::string& b) { ParseOdometryConfig(b, "config.yaml"); }},
  };
}

std::vector<std::string> FilesIn(const fs::path& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  return files;
}

TEST(FuzzCorpora, EverySeedIsAValidFile) {
  for (const FuzzTarget& target : FuzzTargets()) {
    const std::vector<std::string> seeds = FilesIn(fs::path(PDLVO_SOURCE_DIR) / "fuzz" / "corpus" / target.name);
    EXPECT_FALSE(seeds.empty()) << target.name << " has no seed corpus";
    for (const std::string& seed : seeds) {
      SCOPED_TRACE(seed);
      EXPECT_NO_THROW(target.parse(ReadFileBytes(seed)));
    }
  }
}

TEST(FuzzRegressions, EveryKeptInputIsParsedOrRejected) {
  for (const FuzzTarget& target : FuzzTargets()) {
    for (const std::string& input :
         FilesIn(fs::path(PDLVO_SOURCE_DIR) / "test" / "data" / "fuzz_regressions" / target.name)) {
      SCOPED_TRACE(input);
      try {
        target.parse(ReadFileBytes(input));
      } catch (const InputError&) {
        // Rejected with a message: allowed.
      } catch (const std::exception& e) {
        ADD_FAILURE() << "not an InputError: " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace pdlvo
