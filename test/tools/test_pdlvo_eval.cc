// Runs the built pdlvo_eval binary as a user would.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "common/errors.h"
#include "common/json_writer.h"
#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "io/trajectory_io.h"
#include "testing/flat_json.h"
#include "testing/read_text.h"
#include "testing/run_tool.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ParseFlatJson;
using testing::ReadText;
using testing::TempDir;

const std::string kTool = PDLVO_BIN_DIR "/pdlvo_eval";
const std::string kTrajectories = PDLVO_SHARED_DIR "/data/trajectories/";

using RunResult = testing::ToolRun;

// Runs pdlvo_eval with `args`, capturing stdout and stderr in `dir`.
RunResult RunEval(const TempDir& dir, const std::string& args) { return testing::RunTool(dir, kTool, args); }

void ExpectOneErrorLine(const RunResult& result, const std::string& part) {
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.err.rfind("pdlvo_eval: error: ", 0), 0u) << result.err;
  ASSERT_FALSE(result.err.empty());
  EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << "not one line: " << result.err;
  EXPECT_NE(result.err.find(part), std::string::npos) << result.err;
}

// ACCEPTANCE through the tool: the evo figures of data/trajectories/README.md
// (evo v1.36.5, `evo_ape kitti KITTI_00_gt.txt KITTI_00_ORB.txt -a`).
TEST(PdlvoEval, KittiApeJsonMatchesEvo) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  TempDir dir;
  const RunResult run = RunEval(dir, "--gt=" + kTrajectories + "KITTI_00_gt.txt --est=" +
                                         kTrajectories + "KITTI_00_ORB.txt --format=kitti " +
                                         "--metric=ape --align=se3 --json=" + dir.File("ape.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.err.empty()) << run.err;
  EXPECT_NE(run.out.find("rmse\t1.303450"), std::string::npos) << run.out;

  const auto json = ParseFlatJson(ReadText(dir.File("ape.json")));
  EXPECT_EQ(json.at("metric"), "ape");
  EXPECT_EQ(json.at("align"), "se3");
  EXPECT_EQ(json.at("pairs"), "4541");
  EXPECT_NEAR(std::stod(json.at("rmse")), 1.303450, 1e-6);
  EXPECT_NEAR(std::stod(json.at("mean")), 1.156997, 1e-6);
  EXPECT_NEAR(std::stod(json.at("median")), 1.065625, 1e-6);
  EXPECT_NEAR(std::stod(json.at("std")), 0.600282, 1e-6);
  EXPECT_NEAR(std::stod(json.at("min")), 0.069313, 1e-6);
  EXPECT_NEAR(std::stod(json.at("max")), 3.587949, 1e-6);
  // The path length is that of the ground-truth positions.
  const Trajectory gt = ReadKittiTrajectory(kTrajectories + "KITTI_00_gt.txt");
  double expected_path = 0.0;
  for (size_t i = 1; i < gt.size(); ++i) {
    expected_path += (gt[i].T_w_b.translation() - gt[i - 1].T_w_b.translation()).norm();
  }
  const double path = std::stod(json.at("path_length_m"));
  EXPECT_NEAR(path, expected_path, 1e-9);
  EXPECT_NEAR(std::stod(json.at("rmse_percent")), 100.0 * std::stod(json.at("rmse")) / path,
              1e-12);
}

// TUM RPE through the tool equals the library's numbers (the library is
// checked against evo's algorithm in test_trajectory_metrics).
TEST(PdlvoEval, TumRpeJsonMatchesLibrary) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  const std::string gt = kTrajectories + "freiburg1_xyz-groundtruth.txt";
  const std::string est = kTrajectories + "freiburg1_xyz-rgbdslam.txt";
  TempDir dir;
  const RunResult run = RunEval(dir, "--gt=" + gt + " --est=" + est +
                                         " --metric=rpe --align=none --delta=0.5 --delta_unit=m"
                                         " --json=" + dir.File("rpe.json"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto json = ParseFlatJson(ReadText(dir.File("rpe.json")));
  EXPECT_EQ(json.at("metric"), "rpe");
  EXPECT_EQ(json.at("delta_unit"), "m");
  EXPECT_EQ(json.count("path_length_m"), 0u);

  const Trajectory ref = ReadTumTrajectory(gt), estimate = ReadTumTrajectory(est);
  const TrajectoryPair paired = SelectPairs(ref, estimate, AssociateByTime(ref, estimate, 0.01));
  const RpeResult rpe = ComputeRpe(paired.ref, paired.est, {0.5, DeltaUnit::kMeters});
  EXPECT_EQ(json.at("pairs"), std::to_string(rpe.stats.count));
  EXPECT_EQ(std::stod(json.at("rmse")), rpe.stats.rmse);  // %.17g reads back exactly
  EXPECT_EQ(std::stod(json.at("max")), rpe.stats.max);
}

TEST(PdlvoEval, MissingFileIsOneErrorLine) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  TempDir dir;
  const std::string missing = dir.File("nothing.txt");
  const RunResult run = RunEval(dir, "--gt=" + missing + " --est=" + kTrajectories +
                                         "fr2_desk_ORB.txt");
  ExpectOneErrorLine(run, missing);
}

TEST(PdlvoEval, BadFlagValuesAreOneErrorLine) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  TempDir dir;
  const std::string files = "--gt=" + kTrajectories + "KITTI_00_gt.txt --est=" + kTrajectories +
                            "KITTI_00_ORB.txt --format=kitti ";
  ExpectOneErrorLine(RunEval(dir, files + "--metric=ate"), "--metric");
  ExpectOneErrorLine(RunEval(dir, files + "--align=sim4"), "--align");
  ExpectOneErrorLine(RunEval(dir, files + "--metric=rpe --delta=1.5"), "--delta");
  ExpectOneErrorLine(RunEval(dir, "--est=" + kTrajectories + "KITTI_00_ORB.txt"), "--gt");
  // KITTI files pair by line: a different pose count is an error.
  ExpectOneErrorLine(RunEval(dir, "--format=kitti --gt=" + kTrajectories + "KITTI_00_gt.txt " +
                                      "--est=" + kTrajectories + "KITTI_00_gt_times.txt"),
                     "KITTI_00_gt_times.txt");
}

TEST(PdlvoEval, HelpExplainsTheTool) {
  TempDir dir;
  const RunResult run = RunEval(dir, "--help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("--gt"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("-t_max_diff"), std::string::npos) << run.out;
  // Only this tool's flags: not those of glog, linked through the library.
  EXPECT_EQ(run.out.find("-logtostderr"), std::string::npos) << run.out;
}

// The writer behind --json (header-only, shared by all tools).
TEST(JsonObjectWriter, EscapesStringsAndWritesNonFiniteAsNull) {
  JsonObjectWriter json;
  json.AddString("path", "a\"b\\c\nd\x01");
  json.AddNumber("third", 1.0 / 3.0);
  json.AddNumber("nan", std::nan(""));
  json.AddNumber("inf", HUGE_VAL);
  json.AddInteger("count", -42);
  json.AddBool("ok", true);
  EXPECT_EQ(json.ToString(),
            "{\n"
            "  \"path\": \"a\\\"b\\\\c\\nd\\u0001\",\n"
            "  \"third\": 0.33333333333333331,\n"
            "  \"nan\": null,\n"
            "  \"inf\": null,\n"
            "  \"count\": -42,\n"
            "  \"ok\": true\n"
            "}\n");
  EXPECT_EQ(std::stod("0.33333333333333331"), 1.0 / 3.0);  // %.17g reads back exactly
  EXPECT_EQ(JsonObjectWriter().ToString(), "{}\n");
  EXPECT_THROW(json.WriteFile("/nonexistent_dir/x.json"), InputError);
}

}  // namespace
}  // namespace pdlvo
