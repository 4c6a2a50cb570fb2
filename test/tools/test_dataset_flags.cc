// The dataset flags as a user meets them, through the built pdlvo_associate.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "testing/read_text.h"
#include "testing/run_tool.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;
using testing::TempDir;

const std::string kTool = PDLVO_BIN_DIR "/pdlvo_associate";
const std::string kKitti = PDLVO_SHARED_DIR "/data/kitti_2011_09_26_sfnd";

using RunResult = testing::ToolRun;

RunResult RunAssociate(const TempDir& dir, const std::string& args) { return testing::RunTool(dir, kTool, args); }

// Exit status 1 and one error line, the last on stderr (the dataset's
// description and warnings may come before it).
void ExpectOneErrorLine(const RunResult& result, const std::string& part) {
  EXPECT_EQ(result.exit_code, 1);
  ASSERT_FALSE(result.err.empty());
  ASSERT_EQ(result.err.back(), '\n');
  const std::size_t start = result.err.find("pdlvo_associate: error: ");
  ASSERT_NE(start, std::string::npos) << result.err;
  EXPECT_TRUE(start == 0 || result.err[start - 1] == '\n') << result.err;
  EXPECT_EQ(result.err.find('\n', start), result.err.size() - 1) << "not one last line: " << result.err;
  EXPECT_NE(result.err.find(part, start), std::string::npos) << result.err;
}

TEST(DatasetFlags, RealKittiDriveOpensByItsLayout) {
  PDLVO_NEEDS_SHARED_DATA("kitti_2011_09_26_sfnd");
  TempDir dir;
  const RunResult run = RunAssociate(dir, "--sequence=" + kKitti + " --frame=5 --kitti_cameras=2");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("selected in total"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("pdlvo_associate: KITTI raw " + kKitti + ": 78 frames, cameras image_02 (1242x375)"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("pdlvo_associate: warning: "), std::string::npos) << run.err;
}

TEST(DatasetFlags, BadFormatsFoldersAndCamerasAreOneErrorLine) {
  PDLVO_NEEDS_SHARED_DATA("kitti_2011_09_26_sfnd");
  TempDir dir;
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + kKitti + " --format=kitty"),
                     "unknown dataset format 'kitty' (expected auto|pdlvo|kitti|nclt|ford)");
  dir.Write("empty/x.txt", "");
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + dir.File("empty")),
                     dir.File("empty") + ": no known dataset layout");
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + kKitti + " --kitti_cameras=1"),
                     "image_01/data: camera folder does not exist");
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + kKitti + " --format=nclt"),
                     "lb3/Cam1: camera folder does not exist");
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + kKitti + " --format=ford"),
                     "IMAGES/Cam0: camera folder does not exist");
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + kKitti + " --format=ford --ford_x_vehicle_lidar=1,2,3"),
                     "--ford_x_vehicle_lidar needs 6 numbers");
  ExpectOneErrorLine(RunAssociate(dir, "--sequence=" + kKitti + " --frame=78"), "frame 78 out of range (78 frames)");
}

TEST(DatasetFlags, HelpListsTheToolsAndTheDatasetFlags) {
  TempDir dir;
  const RunResult run = RunAssociate(dir, "--help");
  EXPECT_EQ(run.exit_code, 0);
  for (const std::string flag :
       {"-frame", "-format", "-calib_dir", "-kitti_cameras", "-nclt_downscale", "-start_utime", "-ford_cameras",
        "-ford_intrinsics", "-ford_double_rows"})
    EXPECT_NE(run.out.find(flag + " ("), std::string::npos) << flag << "\n" << run.out;
  EXPECT_EQ(run.out.find("-logtostderr"), std::string::npos);
}

}  // namespace
}  // namespace pdlvo
