// The odometry through faults of a recording: a camera's image missing or
// corrupt, scans missing, all cameras dark for a few frames. The run goes on
// with what is there, and the trajectory stays complete and accurate.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "image/image.h"
#include "io/sequence.h"
#include "lidar/lidar_scan_io.h"
#include "odometry/odometry.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 30;

// campus_day with `effects` (scenario YAML lines) added.
std::string RenderCampus(const testing::TempDir& dir, const std::string& name, const std::string& effects) {
  std::ifstream in(PDLVO_DATA_DIR "/scenarios/campus_day.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string yaml = std::regex_replace(text.str(), std::regex("rig: \\.\\./rigs/"),
                                              "rig: " PDLVO_DATA_DIR "/rigs/") + effects;
  std::ofstream(dir.File(name + ".yaml")) << yaml;
  synthetic::SynthesisOptions options;
  options.frames = kFrames;
  options.scale = 0.5;
  synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(dir.File(name + ".yaml")), dir.File(name), options);
  return dir.File(name);
}

struct FaultyRun {
  std::vector<FrameResult> results;
  std::vector<std::vector<std::string>> faults;  // of each frame
  double ate_m = 0.0;
};

FaultyRun RunOdometry(const SequenceReader& reader) {
  Odometry odometry(reader.rig(), OdometryOptions());
  FaultyRun run;
  Trajectory estimate;
  for (int i = 0; i < reader.num_frames(); ++i) {
    const Frame frame = reader.ReadFrameTolerant(i);
    run.results.push_back(odometry.Process(frame));
    run.faults.push_back(frame.faults);
    estimate.push_back({run.results.back().timestamp, run.results.back().T_w_b});
  }
  const Trajectory& gt = *reader.ground_truth();
  const auto pairs = SelectPairs(gt, estimate, AssociateByTime(gt, estimate));
  run.ate_m = ComputeApe(pairs.ref, pairs.est, Alignment::kSE3).stats.rmse;
  return run;
}

TEST(OdometryFaults, MissingImagesAndScansCostOnlyThemselves) {
  testing::TempDir dir;
  const std::string seq = RenderCampus(dir, "campus", "");
  fs::remove(seq + "/cam2/000005.png");
  {  // a truncated PNG
    const std::string png = seq + "/cam3/000009.png";
    fs::resize_file(png, fs::file_size(png) / 2);
  }
  // No scan for six frames (1.8 m of driving): keyframes are due among them.
  for (int i = 14; i < 20; ++i) fs::remove(seq + "/lidar/0000" + std::to_string(i) + ".pcd");
  // A camera saturated white, and a scan of nothing but missing returns.
  const ImageF white = ReadGrayImage(seq + "/cam1/000022.png");
  WriteGrayImage(ImageF(white.rows, white.cols, 255.0f), seq + "/cam1/000022.png");
  {
    LidarScan nan_scan;
    nan_scan.points.resize(500);
    for (auto& p : nan_scan.points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    WritePcdScan(nan_scan, seq + "/lidar/000024.pcd");
  }
  const SequenceReader reader(seq);
  const FaultyRun run = RunOdometry(reader);
  ASSERT_EQ(run.results.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(run.faults[5].size(), 1u);
  EXPECT_EQ(run.faults[9].size(), 1u);
  // Keyframes due without a scan of their own take their depth from the
  // newest keyframe's scan moved by the estimated motion.
  int borrowed = 0;
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_TRUE(run.results[i].tracked) << "frame " << i;
    const bool no_scan = (i >= 14 && i < 20) || i == 24;  // lost, or all NaN
    if (i >= 14 && i < 20) {
      EXPECT_EQ(run.faults[i].size(), 1u) << i;
    }
    EXPECT_EQ(run.results[i].depth_from_earlier_scan, no_scan && run.results[i].keyframe_points >= 0) << "frame " << i;
    if (run.results[i].keyframe) borrowed += run.results[i].depth_from_earlier_scan;
  }
  EXPECT_GE(borrowed, 1);
  EXPECT_TRUE(run.faults[24].empty());  // a valid file, only empty once its NaNs are dropped
  std::printf("campus_day, 30 frames, 2 lost images, 6 lost scans, a white image, an all-NaN scan: ATE %.4f m\n",
              run.ate_m);
  // Measured 0.8 cm on the whole recording; the faults may cost a little.
  EXPECT_LT(run.ate_m, 0.03);
}

TEST(OdometryFaults, RecoversAfterABlackoutOfAllCameras) {
  testing::TempDir dir;
  std::string effects = "effects:\n";
  for (int c = 0; c < 5; ++c)
    effects += "  - {type: blackout, camera: " + std::to_string(c) + ", first_frame: 12, last_frame: 14}\n";
  const SequenceReader reader(RenderCampus(dir, "blackout", effects));
  const FaultyRun run = RunOdometry(reader);
  ASSERT_EQ(run.results.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const bool dark = i >= 12 && i <= 14;
    EXPECT_EQ(run.results[i].tracked, !dark) << "frame " << i;
    EXPECT_EQ(run.results[i].dark_cameras.size(), dark ? 5u : 0u) << "frame " << i;
    if (dark) {
      EXPECT_FALSE(run.results[i].keyframe) << "a dark frame has no points to track";
    }
  }
  std::printf("campus_day, 30 frames, all cameras dark for frames 12-14: ATE %.4f m\n", run.ate_m);
  // The dark frames carry the constant-velocity prediction; after them the
  // frames track the last keyframe before the blackout again.
  EXPECT_LT(run.ate_m, 0.05);
}

}  // namespace
}  // namespace pdlvo
