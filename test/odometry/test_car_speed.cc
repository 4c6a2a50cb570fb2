// The odometry at car speed (car_speed renders, about 1 m per frame, where
// nearly every frame becomes a keyframe): cameras triggered at different
// times, and scans lost on the way.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "io/sequence.h"
#include "odometry/odometry.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

constexpr int kFrames = 36;
// The render starts from rest: the car accelerates at about 5 m/s^2 over its
// first 1.5 s, where the motion of the last frames lags the present by
// metres per second. Accuracies are compared from this frame on (8-10 m/s).
constexpr int kSteadyFrom = 16;

// Renders car_speed at half size with these trigger offsets (empty: all 0).
// Without the roll/pitch vibration: its 7.7 Hz part turns the body by up to
// 0.2 degrees within the 90 ms the triggers spread over, which no motion
// estimated per frame at 10 Hz can describe (measured with it and motion
// blur, 24 frames: ATE 0.66 cm synchronised, 1.75 cm staggered with
// compensation, 11.3 cm without). No motion blur keeps the render short.
std::unique_ptr<SequenceReader> Render(const testing::TempDir& dir, const std::string& name,
                                       const std::vector<double>& offsets_s) {
  synthetic::Scenario scenario = synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/car_speed.yaml");
  scenario.motion.vibration_rad = 0.0;
  scenario.blur_samples = 1;
  for (std::size_t c = 0; c < offsets_s.size(); ++c) scenario.rig.cameras.at(c).time_offset_s = offsets_s[c];
  synthetic::SynthesisOptions options;
  options.frames = kFrames;
  options.scale = 0.5;
  synthetic::SynthesizeSequence(scenario, dir.File(name), options);
  return std::make_unique<SequenceReader>(dir.File(name));
}

struct RunResult {
  int tracked = 0;
  int borrowed_depth = 0;  // keyframes with depth from an earlier scan
  double ate_m = 0.0;         // all frames
  double steady_ate_m = 0.0;  // from kSteadyFrom on
};

RunResult RunOdometry(const SequenceReader& reader, bool compensate = true) {
  OdometryOptions options;
  options.compensate_time_offsets = compensate;
  Odometry odometry(reader.rig(), options);
  Trajectory estimate;
  RunResult run;
  for (int i = 0; i < reader.num_frames(); ++i) {
    const FrameResult r = odometry.Process(reader.ReadFrameTolerant(i));
    run.tracked += r.tracked;
    run.borrowed_depth += r.keyframe && r.depth_from_earlier_scan;
    estimate.push_back({r.timestamp, r.T_w_b});
  }
  const auto pairs = SelectPairs(*reader.ground_truth(), estimate, AssociateByTime(*reader.ground_truth(), estimate));
  run.ate_m = ComputeApe(pairs.ref, pairs.est, Alignment::kSE3).stats.rmse;
  const Trajectory steady(pairs.est.begin() + kSteadyFrom, pairs.est.end());
  const Trajectory steady_truth(pairs.ref.begin() + kSteadyFrom, pairs.ref.end());
  run.steady_ate_m = ComputeApe(steady_truth, steady, Alignment::kSE3).stats.rmse;
  return run;
}

const SequenceReader& Synchronised() {
  static const testing::TempDir dir;
  static const auto reader = Render(dir, "sync", {});
  return *reader;
}

// Cameras that fire 10-90 ms before the frame time: with compensation about
// as accurate as the same scenario rendered synchronised, clearly worse
// without it.
TEST(CarSpeed, CompensationUndoesStaggeredTriggers) {
  testing::TempDir dir;
  const SequenceReader& synchronised = Synchronised();
  const auto staggered = Render(dir, "staggered", {-0.01, -0.03, -0.05, -0.07, -0.09});
  ASSERT_EQ(staggered->rig().cameras[4].time_offset_s, -0.09);  // rig.yaml carries the offsets
  const RunResult sync = RunOdometry(synchronised);
  const RunResult compensated = RunOdometry(*staggered, true);
  const RunResult ignored = RunOdometry(*staggered, false);
  std::printf("car_speed %d frames at half size, ATE of frames %d-%d (all frames): synchronised %.4f m (%.4f m, %d "
              "tracked), staggered with compensation %.4f m (%.4f m, %d), without %.4f m (%.4f m, %d)\n",
              kFrames, kSteadyFrom, kFrames - 1, sync.steady_ate_m, sync.ate_m, sync.tracked, compensated.steady_ate_m,
              compensated.ate_m, compensated.tracked, ignored.steady_ate_m, ignored.ate_m, ignored.tracked);
  EXPECT_EQ(compensated.tracked, kFrames);
  EXPECT_LT(compensated.steady_ate_m, 1.2 * sync.steady_ate_m + 0.003);
  EXPECT_GT(ignored.steady_ate_m, 2.0 * compensated.steady_ate_m);  // a steady offset, largely aligned away
  EXPECT_GT(ignored.ate_m, 3.0 * compensated.ate_m);
}

// A third of the scans lost: the keyframes of those frames take their depth
// from the newest keyframe's scan moved by the estimated motion, and every
// frame is still tracked.
TEST(CarSpeed, KeyframesWithoutAScanBorrowEarlierDepth) {
  testing::TempDir dir;
  const SequenceReader& complete = Synchronised();
  std::filesystem::copy(complete.dir(), dir.File("lossy"), std::filesystem::copy_options::recursive);
  int deleted = 0;
  for (int i = 2; i < kFrames; i += 3) deleted += std::filesystem::remove(SequenceReader(dir.File("lossy")).ScanPath(i));
  ASSERT_EQ(deleted, (kFrames - 2 + 2) / 3);
  const SequenceReader lossy(dir.File("lossy"));
  const RunResult full = RunOdometry(complete);
  const RunResult run = RunOdometry(lossy);
  std::printf("car_speed %d frames, %d scans deleted: ATE %.4f m (%d tracked, %d keyframes with borrowed depth); all "
              "scans: %.4f m (%d tracked)\n",
              kFrames, deleted, run.ate_m, run.tracked, run.borrowed_depth, full.ate_m, full.tracked);
  EXPECT_EQ(run.tracked, kFrames);
  EXPECT_GT(run.borrowed_depth, 0);
  EXPECT_LT(run.ate_m, 1.5 * full.ate_m + 0.01);
}

}  // namespace
}  // namespace pdlvo
