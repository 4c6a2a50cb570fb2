// Runs the built pdlvo_time_offsets binary as a user would, on the staggered
// car_speed render with one camera's offset made 30 ms late in a copy of its
// rig.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "camera/rig.h"
#include "testing/read_text.h"
#include "testing/run_tool.h"
#include "testing/staggered_car_speed.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::kStaggeredOffsetsS;
using testing::TempDir;

// The render's files, linked, under a rig that says camera 1 fires 30 ms
// later than it did.
struct LateCamera {
  LateCamera() {
    const std::filesystem::path source = testing::StaggeredCarSpeedRender().dir.File("seq");
    std::filesystem::create_directories(dir.File("seq"));
    for (const auto& entry : std::filesystem::directory_iterator(source))
      if (entry.path().filename() != "rig.yaml")
        std::filesystem::create_symlink(entry.path(), dir.File("seq/" + entry.path().filename().string()));
    Rig rig = ReadRigYaml((source / "rig.yaml").string());
    rig.cameras.at(1).time_offset_s += 0.03;
    WriteRigYaml(rig, dir.File("seq/rig.yaml"));
  }
  TempDir dir;
};

const LateCamera& Late() {
  static const LateCamera late;
  return late;
}

testing::ToolRun RunOffsets(const std::string& args) {
  const TempDir& dir = Late().dir;
  return testing::RunTool(dir, PDLVO_BIN_DIR "/pdlvo_time_offsets", "--sequence=" + dir.File("seq") + " " + args);
}

TEST(PdlvoTimeOffsets, MendsTheLateCameraAndSettles) {
  const TempDir& dir = Late().dir;
  std::filesystem::remove(dir.File("out_rig.yaml"));
  const testing::ToolRun r =
      RunOffsets("--cameras=1,2 --shifts_ms=-45,-30,-15,0,15 --first=2 --last=14 --step=2 --gap=2 --passes=2 "
                 "--json=" + dir.File("offsets.json") + " --out_rig=" + dir.File("out_rig.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Pass 1 mends camera 1, whose RMSE falls most; in pass 2 no camera would
  // move by more than half a step.
  EXPECT_NE(r.out.find("pass 1: camera 1's RMSE falls most"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("settled"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("a camera was mended: search again"), std::string::npos) << r.out;
  const Rig corrected = ReadRigYaml(dir.File("out_rig.yaml"));
  ASSERT_EQ(corrected.num_cameras(), 5);
  // Camera 1 back at its true offset, within the estimate's noise on this
  // half-size render; the others, camera 2 searched too, as the rig gives them.
  EXPECT_NEAR(corrected.cameras[1].time_offset_s, kStaggeredOffsetsS[1], 0.006) << r.out;
  for (int c : {0, 2, 3, 4}) EXPECT_DOUBLE_EQ(corrected.cameras[c].time_offset_s, kStaggeredOffsetsS[c]) << r.out;
  const std::string json = testing::ReadText(dir.File("offsets.json"));
  EXPECT_NE(json.find("\"pairs\": 7"), std::string::npos) << json;
  EXPECT_NE(json.find("\"camera_to_mend\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"settled\": true"), std::string::npos) << json;
}

TEST(PdlvoTimeOffsets, BadInputIsOneLineError) {
  const TempDir& dir = Late().dir;
  // The last line of stderr (the lines before it say what was opened).
  const auto error_of = [](const testing::ToolRun& r) {
    EXPECT_EQ(r.exit_code, 1);
    const std::size_t start = r.err.rfind('\n', r.err.size() - 2) + 1;  // npos + 1 = 0: the only line
    const std::string last = r.err.substr(start);
    EXPECT_EQ(last.rfind("pdlvo_time_offsets: error: ", 0), 0u) << r.err;
    return last;
  };
  EXPECT_NE(error_of(RunOffsets("--cameras=7")).find("7 is not a camera of the rig"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--shifts_ms=0,10")).find("at least three shifts"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--shifts_ms=0,-10,10")).find("must increase"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--step=0")).find("--step and --gap must be at least 1"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--passes=0")).find("--passes must be at least 1"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--cameras=1,1")).find("1 is given twice"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--shifts_ms=-10,10,20")).find("must include 0"), std::string::npos);
  // A reference with no pose near any frame's time.
  dir.Write("far.tum", "1000.0 0 0 0 0 0 0 1\n1000.1 1 0 0 0 0 0 1\n");
  EXPECT_NE(error_of(RunOffsets("--reference=" + dir.File("far.tum"))).find("has reference poses"), std::string::npos);
  EXPECT_NE(error_of(RunOffsets("--reference=" + dir.File("missing.tum"))).find("missing.tum"), std::string::npos);
}

}  // namespace
}  // namespace pdlvo
