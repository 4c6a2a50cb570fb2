// Runs the built pdlvo_run binary as a user would and checks its outputs.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl/io/pcd_io.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/trajectory_io.h"
#include "lidar/lidar_scan_io.h"
#include "odometry/odometry_config.h"
#include "synthetic/synthesizer.h"
#include "testing/flat_json.h"
#include "testing/read_text.h"
#include "testing/run_tool.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ParseFlatJson;
using testing::ReadText;
using testing::TempDir;

const std::string kTool = PDLVO_BIN_DIR "/pdlvo_run";

// campus_day, 8 frames at half size.
struct RenderedSequence {
  RenderedSequence() {
    synthetic::SynthesisOptions options;
    options.frames = 8;
    options.scale = 0.5;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"),
                                  dir.File("seq"), options);
  }
  TempDir dir;
};

// Rendered once for all tests.
std::string Sequence() {
  static const RenderedSequence rendered;
  return rendered.dir.File("seq");
}

using RunResult = testing::ToolRun;

// pdlvo_run with `args`, its output folder `dir`/o.
RunResult RunTool(const TempDir& dir, const std::string& args) {
  return testing::RunTool(dir, kTool, "--out='" + dir.File("o") + "' " + args);
}

TEST(PdlvoRun, WritesEveryOutput) {
  TempDir dir;
  const RunResult run = RunTool(dir, "--sequence=" + Sequence() + " --max_frames=6");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Progress redrawn in place, then the summary.
  EXPECT_NE(run.err.find("\rpdlvo_run: frame 6/6 (6 tracked)"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("frames/s, ETA"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("6 frames, 6 tracked"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("ATE (SE(3) aligned)"), std::string::npos) << run.out;

  const auto metrics = ParseFlatJson(ReadText(dir.File("o/metrics.json")));
  for (const char* key : {"frames", "tracked_frames", "keyframes", "map_points", "path_length_m", "gt_path_length_m",
                          "ate_rmse_m", "ate_percent", "rpe_trans_rmse_m", "rpe_delta_s", "rpe_delta_frames",
                          "tracking_ms_median", "ba_ms_median", "frame_ms_mean", "realtime_factor", "read_ms_mean",
                          "wall_realtime_factor"}) {
    EXPECT_EQ(metrics.count(key), 1u) << key;
  }
  // The real-time factor counts the odometry's work, not the reads: the
  // 0.2 s frame interval of campus_day over frame_ms_mean.
  EXPECT_NEAR(std::stod(metrics.at("realtime_factor")), 200.0 / std::stod(metrics.at("frame_ms_mean")),
              1e-6 * std::stod(metrics.at("realtime_factor")));
  EXPECT_GT(std::stod(metrics.at("read_ms_mean")), 0.0);
  EXPECT_LT(std::stod(metrics.at("wall_realtime_factor")), std::stod(metrics.at("realtime_factor")));
  EXPECT_EQ(metrics.at("frames"), "6");
  EXPECT_EQ(metrics.at("rpe_delta_s"), "1");
  EXPECT_EQ(metrics.at("rpe_delta_frames"), "5");  // campus_day runs at 5 frames/s
  EXPECT_LT(std::stod(metrics.at("ate_rmse_m")), 0.05);
  EXPECT_GT(std::stod(metrics.at("realtime_factor")), 0.0);
  EXPECT_NEAR(std::stod(metrics.at("path_length_m")), std::stod(metrics.at("gt_path_length_m")), 0.05);

  const Trajectory keyframes = ReadTumTrajectory(dir.File("o/keyframes.tum"));
  EXPECT_EQ(std::to_string(keyframes.size()), metrics.at("keyframes"));
  const LidarScan map = ReadPcdScan(dir.File("o/map.pcd"));
  EXPECT_GT(map.size(), 500u);
  EXPECT_EQ(std::to_string(map.size()), metrics.at("map_points"));
  pcl::PointCloud<pcl::PointXYZI> pcl_map;
  ASSERT_EQ(pcl::io::loadPCDFile(dir.File("o/map.pcd"), pcl_map), 0);
  EXPECT_EQ(pcl_map.size(), map.size());

  const cv::Mat plot = cv::imread(dir.File("o/trajectory.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.cols, 1200);
  EXPECT_EQ(plot.rows, 900);
  cv::Mat grey;
  cv::cvtColor(plot, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey < 250), 5000);

  EXPECT_NO_THROW(ReadOdometryConfig(dir.File("o/config_effective.yaml")));
}

TEST(PdlvoRun, WithoutASequenceRendersTheBuiltInDefaultOnceAndRunsIt) {
  TempDir dir;
  // What an interrupted first render leaves behind must not pass for the cache.
  std::filesystem::create_directories(dir.File("o/default_sequence.partial/cam0"));
  dir.Write("o/default_sequence.partial/meta.yaml", "scenario: campus_day\n");
  const RunResult first = RunTool(dir, "");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("rendering the built-in campus_day sequence"), std::string::npos) << first.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("o/default_sequence.partial")));
  auto metrics = ParseFlatJson(ReadText(dir.File("o/metrics.json")));
  EXPECT_EQ(metrics.at("frames"), "60");
  EXPECT_EQ(metrics.at("tracked_frames"), "60");
  EXPECT_LT(std::stod(metrics.at("ate_rmse_m")), 0.05);
  // The second run takes the cached sequence.
  const RunResult second = RunTool(dir, "--max_frames=5");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(second.err.find("rendering"), std::string::npos) << second.err;
  metrics = ParseFlatJson(ReadText(dir.File("o/metrics.json")));
  EXPECT_EQ(metrics.at("frames"), "5");
}

TEST(PdlvoRun, EffectiveConfigReproducesTheRun) {
  TempDir dir;
  dir.Write("config.yaml",
            "tracking:\n  cross_view: false\n  loss: cauchy\nselection:\n  target_total: 1500\nwindow_size: 4\n");
  const std::string frames = "--sequence=" + Sequence() + " --max_frames=6";
  ASSERT_EQ(RunTool(dir, frames + " --config=" + dir.File("config.yaml")).exit_code, 0);
  const std::string first = ReadText(dir.File("o/trajectory.tum"));
  std::filesystem::rename(dir.File("o"), dir.File("first"));
  ASSERT_EQ(RunTool(dir, frames + " --config=" + dir.File("first/config_effective.yaml")).exit_code, 0);
  EXPECT_EQ(ReadText(dir.File("o/trajectory.tum")), first);
  EXPECT_EQ(ReadText(dir.File("o/config_effective.yaml")), ReadText(dir.File("first/config_effective.yaml")));
  // The command in its header repeats the reader flags given.
  ASSERT_EQ(RunTool(dir, frames + " --format=pdlvo --config=" + dir.File("first/config_effective.yaml")).exit_code, 0);
  EXPECT_NE(ReadText(dir.File("o/config_effective.yaml")).find("--sequence=" + Sequence() + " --format=pdlvo --start_frame=0"),
            std::string::npos);
  const OdometryOptions used = ReadOdometryConfig(dir.File("o/config_effective.yaml"));
  EXPECT_FALSE(used.tracking.cross_view);
  EXPECT_EQ(used.tracking.loss, "cauchy");
  EXPECT_EQ(used.selection.target_total, 1500);
  EXPECT_EQ(used.window_size, 4);
  // And the config changed the run.
  std::filesystem::remove_all(dir.File("o"));
  ASSERT_EQ(RunTool(dir, frames).exit_code, 0);
  EXPECT_NE(ReadText(dir.File("o/trajectory.tum")), first);
}

TEST(PdlvoRun, FlagsGivenOverrideTheConfig) {
  TempDir dir;
  dir.Write("config.yaml", "tracking:\n  cross_view: false\n  cameras: [1, 2]\nrun_ba: false\ngood_rmse_factor: 2\n");
  const std::string args = "--sequence=" + Sequence() + " --max_frames=1 --config=" + dir.File("config.yaml");
  ASSERT_EQ(RunTool(dir, args).exit_code, 0);
  OdometryOptions used = ReadOdometryConfig(dir.File("o/config_effective.yaml"));
  EXPECT_FALSE(used.tracking.cross_view);
  EXPECT_EQ(used.tracking.cameras, (std::vector<int>{1, 2}));
  EXPECT_FALSE(used.run_ba);
  EXPECT_EQ(used.good_rmse_factor, 2.0);
  EXPECT_EQ(ReadTumTrajectory(dir.File("o/keyframes.tum")).size(), 1u);  // the first frame, also without BA
  // Given flags win, even when they repeat the built-in default.
  ASSERT_EQ(RunTool(dir, args + " --cross_view=true --cameras=all --ba=true").exit_code, 0);
  used = ReadOdometryConfig(dir.File("o/config_effective.yaml"));
  EXPECT_TRUE(used.tracking.cross_view);
  EXPECT_TRUE(used.tracking.cameras.empty());
  EXPECT_TRUE(used.run_ba);
  EXPECT_EQ(used.good_rmse_factor, 2.0);  // not given: the file's
}

TEST(PdlvoRun, SequentialRepeatsBitForBitAndThreadedRunsTrackAsWell) {
  TempDir dir;
  const std::string frames = "--sequence=" + Sequence() + " --max_frames=8";
  ASSERT_EQ(RunTool(dir, frames + " --sequential --num_threads=1").exit_code, 0);
  EXPECT_FALSE(ReadOdometryConfig(dir.File("o/config_effective.yaml")).mapping_thread);
  const std::string first = ReadText(dir.File("o/trajectory.tum"));
  ASSERT_EQ(RunTool(dir, frames + " --sequential --num_threads=1").exit_code, 0);
  EXPECT_EQ(ReadText(dir.File("o/trajectory.tum")), first);
  // The default: reading ahead, the BA on its own thread, and here its
  // evaluations on two more.
  const RunResult two = RunTool(dir, frames + " --num_threads=2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const OdometryOptions used = ReadOdometryConfig(dir.File("o/config_effective.yaml"));
  EXPECT_EQ(used.ba.num_threads, 2);
  EXPECT_TRUE(used.mapping_thread);
  const auto metrics = ParseFlatJson(ReadText(dir.File("o/metrics.json")));
  EXPECT_EQ(metrics.at("tracked_frames"), "8");
  EXPECT_LT(std::stod(metrics.at("ate_rmse_m")), 0.05);
  EXPECT_GT(std::stod(metrics.at("wall_ms_per_frame")), 0.0);
  const RunResult bad = RunTool(dir, frames + " --num_threads=0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--num_threads"), std::string::npos) << bad.err;
}

TEST(PdlvoRun, BadConfigsAreOneLineErrorsNamingFileAndKey) {
  TempDir dir;
  const struct {
    std::string yaml, key;
  } cases[] = {
      {"tracking:\n  cross_veiw: false\n", "'cross_veiw'"},
      {"tracking:\n  cameras: [7]\n", "'cameras'"},  // the rig has 5
      {"keyframe:\n  flow_t_weight: -3\n", "'flow_t_weight'"},
  };
  for (const auto& c : cases) {
    dir.Write("bad.yaml", c.yaml);
    const RunResult run = RunTool(dir, "--sequence=" + Sequence() + " --max_frames=1 --config=" + dir.File("bad.yaml"));
    EXPECT_EQ(run.exit_code, 1) << c.yaml;
    EXPECT_EQ(run.err.rfind("pdlvo_run: error: " + dir.File("bad.yaml"), 0), 0u) << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "not one line: " << run.err;
    EXPECT_NE(run.err.find(c.key), std::string::npos) << run.err;
  }
  const RunResult flag = RunTool(dir, "--sequence=" + Sequence() + " --cameras=0,9");
  EXPECT_EQ(flag.exit_code, 1);
  EXPECT_NE(flag.err.find("--cameras"), std::string::npos) << flag.err;
}

TEST(PdlvoRun, WithoutGroundTruthWritesNoGroundTruthFigures) {
  TempDir dir;
  std::filesystem::copy(Sequence(), dir.File("seq"), std::filesystem::copy_options::recursive);
  std::filesystem::remove(dir.File("seq/groundtruth.tum"));
  const RunResult run = RunTool(dir, "--sequence=" + dir.File("seq") + " --max_frames=4");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.find("ATE"), std::string::npos) << run.out;
  EXPECT_EQ(run.err.find("ATE"), std::string::npos) << run.err;
  const auto metrics = ParseFlatJson(ReadText(dir.File("o/metrics.json")));
  EXPECT_EQ(metrics.at("frames"), "4");
  EXPECT_EQ(metrics.count("path_length_m"), 1u);
  EXPECT_EQ(metrics.count("realtime_factor"), 1u);
  for (const char* key : {"gt_path_length_m", "ate_rmse_m", "ate_percent", "rpe_trans_rmse_m"})
    EXPECT_EQ(metrics.count(key), 0u) << key;
  const cv::Mat plot = cv::imread(dir.File("o/trajectory.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(plot.empty());
  EXPECT_EQ(plot.cols, 1200);
}

// The timing.csv row of frame `index`, as column -> value.
std::map<std::string, std::string> TimingRow(const std::string& csv, int index) {
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  const auto split = [](const std::string& text) {
    std::vector<std::string> cells;
    std::stringstream cell_stream(text);
    std::string cell;
    while (std::getline(cell_stream, cell, ',')) cells.push_back(cell);
    if (!text.empty() && text.back() == ',') cells.emplace_back();
    return cells;
  };
  const std::vector<std::string> names = split(header);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells.empty() || cells[0] != std::to_string(index)) continue;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) row[names[i]] = cells[i];
    return row;
  }
  ADD_FAILURE() << "no row for frame " << index;
  return {};
}

TEST(PdlvoRun, AMissingImageOrACorruptScanCostsOnlyItself) {
  TempDir dir;
  std::filesystem::copy(Sequence(), dir.File("seq"), std::filesystem::copy_options::recursive);
  std::filesystem::remove(dir.File("seq/cam2/000003.png"));
  std::filesystem::resize_file(dir.File("seq/lidar/000005.pcd"), 300);
  const RunResult run = RunTool(dir, "--sequence=" + dir.File("seq"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("pdlvo_run: frame 3: " + dir.File("seq/cam2/000003.png") +
                         ": image file does not exist; going on without it"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("pdlvo_run: frame 5: " + dir.File("seq/lidar/000005.pcd")), std::string::npos) << run.err;
  EXPECT_EQ(ReadTumTrajectory(dir.File("o/trajectory.tum")).size(), 8u);  // complete
  const std::string timing = ReadText(dir.File("o/timing.csv"));
  EXPECT_EQ(TimingRow(timing, 3)["missing_cameras"], "2");
  EXPECT_EQ(TimingRow(timing, 3)["tracked"], "1");  // four cameras of five track
  EXPECT_EQ(TimingRow(timing, 4)["missing_cameras"], "");
  EXPECT_EQ(TimingRow(timing, 5)["scan_points"], "0");
  EXPECT_NE(TimingRow(timing, 4)["scan_points"], "0");
  EXPECT_GT(std::stod(TimingRow(timing, 4)["read_ms"]), 0.0);
  // Keyframe cues: none for the first keyframe, measured for tracked frames.
  EXPECT_EQ(TimingRow(timing, 0)["flow_t"], "");
  EXPECT_EQ(TimingRow(timing, 0)["log_brightness"], "");
  EXPECT_GT(std::stod(TimingRow(timing, 4)["flow_t"]), 0.0);
  EXPECT_GT(std::stod(TimingRow(timing, 4)["visible_fraction"]), 0.5);
  const auto metrics = ParseFlatJson(ReadText(dir.File("o/metrics.json")));
  EXPECT_EQ(metrics.at("frames_with_faults"), "2");
  EXPECT_EQ(metrics.at("tracked_frames"), "8");
}

}  // namespace
}  // namespace pdlvo
