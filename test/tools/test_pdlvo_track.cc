// Runs the built pdlvo_track binary as a user would, on a car_speed render
// whose cameras fire at staggered times.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "testing/flat_json.h"
#include "testing/read_text.h"
#include "testing/run_tool.h"
#include "testing/staggered_car_speed.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;
using testing::TempDir;

const testing::StaggeredCarSpeed& Render() { return testing::StaggeredCarSpeedRender(); }

struct RunResult : testing::ToolRun {
  std::string json_text;
  std::map<std::string, std::string> json;  // the scalar members
};

// The text of the array member `key` of `json`: [[...], ...].
std::string ArrayMember(const std::string& json, const std::string& key) {
  const std::size_t start = json.find("\"" + key + "\": [");
  if (start == std::string::npos) return "";
  const std::size_t open = json.find('[', start), close = json.find("]]", open);
  return close == std::string::npos ? "" : json.substr(open, close + 2 - open);
}

RunResult RunTrack(const std::string& args) {
  const TempDir& dir = Render().dir;
  std::remove(dir.File("out.json").c_str());
  RunResult result;
  const std::string tool_args = "--sequence=" + dir.File("seq") + " " + args + " --json=" + dir.File("out.json");
  static_cast<testing::ToolRun&>(result) = testing::RunTool(dir, PDLVO_BIN_DIR "/pdlvo_track", tool_args);
  result.json_text = ReadText(dir.File("out.json"));
  if (!result.json_text.empty()) result.json = testing::ParseFlatJson(result.json_text);
  return result;
}

// The translation of t_cur_kf_m in a run's JSON.
Eigen::Vector3d TranslationOf(const RunResult& r) {
  const std::size_t at = r.json_text.find("\"t_cur_kf_m\": [");
  double x = 0, y = 0, z = 0;
  EXPECT_NE(at, std::string::npos) << r.json_text;
  if (at != std::string::npos) {
    EXPECT_EQ(std::sscanf(r.json_text.c_str() + at, "\"t_cur_kf_m\": [%lf, %lf, %lf]", &x, &y, &z), 3);
  }
  return Eigen::Vector3d(x, y, z);
}

// The cameras' capture times follow the body's motion given by --twist: the
// ground truth's steps (each frame's cameras fire within the step before
// it), the initial guess over the two frames, or none (every camera at the
// frame time). Measured: 1.10 cm, 1.90 cm and 1.23 cm; on PandaSet's
// real rig, whose body pitches at up to 3.5 degrees per second, the ground
// truth's steps bring frame 35 from 1.6 cm / 0.20 degrees to 0.2 cm / 0.04
// degrees (docs/measurements.md).
TEST(PdlvoTrack, CameraTriggerTimesFollowTheMotion) {
  const RunResult gt = RunTrack("--keyframe=16 --frame=17 --init=gt --twist=gt");
  ASSERT_EQ(gt.exit_code, 0) << gt.err;
  const RunResult init = RunTrack("--keyframe=16 --frame=17 --init=gt --twist=init");
  const RunResult none = RunTrack("--keyframe=16 --frame=17 --init=gt --twist=none");
  ASSERT_EQ(gt.json.at("success"), "true");
  const double gt_error = std::stod(gt.json.at("trans_err_m"));
  const double init_error = std::stod(init.json.at("trans_err_m")), none_error = std::stod(none.json.at("trans_err_m"));
  std::printf("staggered car_speed, frame 17 against 16: error %.4f m (--twist=gt), %.4f m (init), %.4f m (none)\n",
              gt_error, init_error, none_error);
  EXPECT_LT(gt_error, 0.02);
  // Each choice reaches the problem: the estimates part by more than a
  // millimetre (measured 11.8 mm and 4.5 mm), even where their errors may come
  // out alike.
  const Eigen::Vector3d t_gt = TranslationOf(gt), t_init = TranslationOf(init), t_none = TranslationOf(none);
  std::printf("estimates part by %.4f m (init) and %.4f m (none) from --twist=gt\n", (t_init - t_gt).norm(),
              (t_none - t_gt).norm());
  EXPECT_GT((t_init - t_gt).norm(), 1e-3);
  EXPECT_GT((t_none - t_gt).norm(), 1e-3);
}

TEST(PdlvoTrack, ReportsEveryPairsFigures) {
  const RunResult r = RunTrack("--keyframe=16 --frame=17 --init=gt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"pair_residuals", "pair_rmse", "pair_inlier_fraction"}) {
    const std::string matrix = ArrayMember(r.json_text, key);
    // 5 cameras: [[5 numbers], ... 5 rows].
    EXPECT_EQ(std::count(matrix.begin(), matrix.end(), '['), 6) << key << " = " << matrix;
    EXPECT_EQ(std::count(matrix.begin(), matrix.end(), ','), 24) << key << " = " << matrix;
  }
}

// A start turned 10 degrees off the truth leads the track into a wrong minimum
// that still passes the verdict; with --guesses one of the guesses turned by
// the odometry's 2 degrees about an axis (guesses 2-7) finds the motion over
// the 1.6 m of two frames, and the JSON says which guess won.
TEST(PdlvoTrack, GuessesFindTheMotionFromATurnedStart) {
  const std::string start = "--keyframe=15 --frame=17 --init=gt --perturb_rot_deg=10 --seed=1";
  const RunResult alone = RunTrack(start);
  const RunResult guesses = RunTrack(start + " --guesses");
  ASSERT_FALSE(alone.json.empty()) << alone.err;
  ASSERT_EQ(guesses.exit_code, 0) << guesses.err;
  ASSERT_EQ(guesses.json.at("success"), "true");
  const double alone_error = std::stod(alone.json.at("trans_err_m"));
  const double guesses_error = std::stod(guesses.json.at("trans_err_m"));
  const int guess = std::stoi(guesses.json.at("guess"));
  std::printf("10 degrees off: error %.4f m alone, %.4f m with guesses (guess %d)\n", alone_error, guesses_error,
              guess);
  EXPECT_EQ(alone.json.at("success"), "true");  // the wrong minimum passes
  EXPECT_GT(alone_error, 0.3);
  EXPECT_GE(guess, 2);
  EXPECT_LE(guess, 7);
  EXPECT_LT(guesses_error, 0.1);
  EXPECT_NE(guesses.out.find("from guess " + std::to_string(guess)), std::string::npos) << guesses.out;
}

// --init_translation_scale starts the track shorter along the motion: with
// one level and one iteration the estimate stays near where it started.
TEST(PdlvoTrack, InitTranslationScaleStartsShorter) {
  const TempDir& dir = Render().dir;
  {
    std::ofstream config(dir.File("one_step.yaml"));
    config << "tracking: {max_levels: 1, iterations_per_solve: 1}\n";
  }
  const std::string args = "--keyframe=15 --frame=17 --init=gt --twist=gt --config=" + dir.File("one_step.yaml");
  const RunResult from_truth = RunTrack(args);
  const RunResult shorter = RunTrack(args + " --init_translation_scale=0.8");
  ASSERT_FALSE(from_truth.json.empty()) << from_truth.err;
  ASSERT_FALSE(shorter.json.empty()) << shorter.err;
  const Eigen::Vector3d t_truth = TranslationOf(from_truth), t_shorter = TranslationOf(shorter);
  std::printf("one step from the truth: %.4f m; from 0.8 of it: %.4f m\n", t_truth.norm(), t_shorter.norm());
  EXPECT_GT(t_truth.norm(), 1.0);  // the car covers about 1.6 m in two frames
  EXPECT_LT(t_shorter.norm(), t_truth.norm() - 0.02);
  const RunResult bad = RunTrack("--keyframe=15 --frame=17 --init=gt --init_translation_scale=0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--init_translation_scale"), std::string::npos) << bad.err;
}

TEST(PdlvoTrack, BadTwistIsOneErrorLine) {
  const RunResult r = RunTrack("--keyframe=16 --frame=17 --twist=sideways");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.rfind("pdlvo_track: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("--twist"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

}  // namespace
}  // namespace pdlvo
