// Runs the built pdlvo_ba binary as a user would, on a short campus_day
// render at half size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "testing/read_text.h"
#include "testing/run_tool.h"
#include "testing/rendered_sequence.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;
using testing::TempDir;

// campus_day, 7 frames at half size.
const testing::RenderedSequence& Render() {
  static const testing::RenderedSequence rendered("campus_day", 7, 0.5);
  return rendered;
}

struct RunResult : testing::ToolRun {
  std::string json_text;
};

RunResult RunBA(const std::string& args) {
  const TempDir& dir = Render().dir;
  std::remove(dir.File("out.json").c_str());
  RunResult result;
  const std::string tool_args =
      "--sequence=" + Render().path() + " --keyframes=0,2,4,6 " + args + " --json=" + dir.File("out.json");
  static_cast<testing::ToolRun&>(result) = testing::RunTool(dir, PDLVO_BIN_DIR "/pdlvo_ba", tool_args);
  result.json_text = ReadText(dir.File("out.json"));
  return result;
}

std::string WriteConfig(const std::string& name, const std::string& text) {
  const std::string path = Render().dir.File(name);
  std::ofstream(path) << text;
  return path;
}

// The translation error of the JSON's object `which` ("before", "after").
double TranslationError(const std::string& json, const std::string& which) {
  std::smatch match;
  const std::regex error("\"" + which + "\": \\{\\s*\"trans_err_m\": ([-0-9.eE+]+)");
  return std::regex_search(json, match, error) ? std::stod(match[1]) : -1.0;
}

// The per-keyframe length ratios of the JSON, in keyframe order.
std::vector<double> LengthRatios(const std::string& json) {
  std::vector<double> ratios;
  const std::regex ratio("\"length_ratio\": ([-0-9.eE+]+)");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), ratio); it != std::sregex_iterator(); ++it)
    ratios.push_back(std::stod((*it)[1]));
  return ratios;
}

// A window stretched by 2% along the path (every keyframe's distance from
// the first 1.02 x the truth's) is pulled back by the odometry's window BA
// (the finest level only), and the report says so per keyframe.
TEST(PdlvoBa, OdometryConfigRefinesAStretchedWindow) {
  const std::string config = WriteConfig("odometry.yaml", "ba: {iterations_per_level: 10}\n");
  const RunResult r = RunBA("--noise_rot_deg=0 --noise_trans_m=0 --stretch=1.02 --config=" + config);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The stretch reached the window (RMSE over the keyframes, the first exact).
  const double before = TranslationError(r.json_text, "before"), after = TranslationError(r.json_text, "after");
  std::printf("error before %.4f m, after %.4f m\n", before, after);
  EXPECT_GT(before, 0.01);  // measured 0.0161 m
  EXPECT_LT(after, before / 4);
  const std::vector<double> ratios = LengthRatios(r.json_text);
  ASSERT_EQ(ratios.size(), 3u) << r.json_text;
  for (double ratio : ratios) {
    std::printf("length ratio %.5f\n", ratio);
    EXPECT_NEAR(ratio, 1.0, 0.005);
  }
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;  // summary, errors, 3 keyframes
  EXPECT_NE(r.out.find("keyframe 6:"), std::string::npos) << r.out;
}

TEST(PdlvoBa, UnknownConfigKeyIsOneErrorLineNamingIt) {
  const std::string config = WriteConfig("bad.yaml", "ba: {iterations: 3}\n");
  const RunResult r = RunBA("--config=" + config);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("pdlvo_ba: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("iterations"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace pdlvo
