#include "odometry/odometry.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "io/sequence.h"
#include "io/trajectory_io.h"
#include "synthetic/synthesizer.h"
#include "testing/rendered_sequence.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

struct Rendered : testing::RenderedSequence {
  explicit Rendered(int frames) : RenderedSequence("campus_day", frames, 0.5) {}
  std::vector<FrameResult> Results(int frames, const OdometryOptions& options) const {
    Odometry odometry(reader->rig(), options);
    std::vector<FrameResult> results;
    for (int i = 0; i < frames; ++i) results.push_back(odometry.Process(reader->ReadFrame(i)));
    return results;
  }
  Trajectory Run(int frames, int* tracked) const {
    Trajectory estimate;
    *tracked = 0;
    for (const FrameResult& r : Results(frames, OdometryOptions())) {
      *tracked += r.tracked;
      estimate.push_back({r.timestamp, r.T_w_b});
    }
    return estimate;
  }
};

const Rendered& Campus() {
  static const Rendered rendered(30);
  return rendered;
}

TEST(Odometry, TracksCampusDayWithCentimetreAccuracy) {
  const Rendered& r = Campus();
  int tracked = 0;
  const Trajectory estimate = r.Run(30, &tracked);
  EXPECT_EQ(tracked, 30);
  const auto pairs = SelectPairs(*r.reader->ground_truth(), estimate, AssociateByTime(*r.reader->ground_truth(), estimate));
  ASSERT_EQ(pairs.est.size(), 30u);
  const ApeResult ape = ComputeApe(pairs.ref, pairs.est, Alignment::kSE3);
  std::printf("campus_day, 30 frames at half size: ATE %.4f m (%.3f%% of %.2f m)\n", ape.stats.rmse, ape.rmse_percent,
              ape.path_length_m);
  // 60 frames measured 1.5 cm (0.09%); LiDAR depth keeps the scale.
  EXPECT_LT(ape.stats.rmse, 0.03);
  EXPECT_LT(ape.rmse_percent, 0.5);
}

int CountKeyframes(const std::vector<FrameResult>& results) {
  int keyframes = 0;
  for (const FrameResult& r : results) keyframes += r.keyframe;
  return keyframes;
}

std::vector<int> KeyframeIndices(const std::vector<FrameResult>& results) {
  std::vector<int> indices;
  for (const FrameResult& r : results)
    if (r.keyframe) indices.push_back(r.index);
  return indices;
}

// Each criterion alone, in cases whose keyframes are known without the rule's
// code: only the gap (every third frame), a flow weight no motion stays under
// (every frame), the default rule (keyframes by the flow, sooner when the
// flow weighs more).
TEST(Odometry, KeyframesFollowEachCriterion) {
  const Rendered& r = Campus();
  OdometryOptions gap_only;
  gap_only.keyframe.flow_t_weight = gap_only.keyframe.flow_rt_weight = gap_only.keyframe.brightness_weight = 0.0;
  gap_only.keyframe.min_visible_fraction = gap_only.keyframe.min_inlier_fraction = 0.0;
  gap_only.keyframe.max_gap = 3;
  const std::vector<FrameResult> by_gap = r.Results(13, gap_only);
  EXPECT_EQ(KeyframeIndices(by_gap), (std::vector<int>{0, 3, 6, 9, 12}));
  EXPECT_FALSE(by_gap[0].cues.has_value());  // the first keyframe has none to compare with

  OdometryOptions eager_flow = gap_only;
  eager_flow.keyframe.flow_t_weight = 1e6;  // any translation is a keyframe's worth
  EXPECT_EQ(KeyframeIndices(r.Results(6, eager_flow)), (std::vector<int>{0, 1, 2, 3, 4, 5}));

  const OdometryOptions defaults;
  const std::vector<FrameResult> results = r.Results(20, defaults);
  int last_keyframe = 0, before_the_gap = 0;
  for (std::size_t i = 1; i < results.size(); ++i) {
    const FrameResult& f = results[i];
    ASSERT_TRUE(f.tracked) << i;
    ASSERT_TRUE(f.cues.has_value()) << i;
    // The view drifts away from the keyframe's: the flow grows between keyframes.
    if (static_cast<int>(i) - last_keyframe > 1) {
      EXPECT_GT(f.cues->flow_t, results[i - 1].cues->flow_t) << i;
    }
    if (f.keyframe) {
      before_the_gap += static_cast<int>(i) - last_keyframe < defaults.keyframe.max_gap;
      last_keyframe = static_cast<int>(i);
    }
  }
  EXPECT_GE(before_the_gap, 2);  // the flow, not the gap, made them
  OdometryOptions eager = defaults;
  eager.keyframe.flow_t_weight *= 2.0;
  EXPECT_GT(CountKeyframes(r.Results(20, eager)), CountKeyframes(results));
}

TEST(Odometry, IsDeterministic) {
  const Rendered& r = Campus();
  int t1 = 0, t2 = 0;
  const Trajectory a = r.Run(10, &t1), b = r.Run(10, &t2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].T_w_b.matrix(), b[i].T_w_b.matrix()) << i;
}

TEST(Odometry, ToolWritesReadableOutputs) {
  const Rendered& r = Campus();
  testing::TempDir out;
  const std::string run = std::string(PDLVO_BIN_DIR) + "/pdlvo_run --sequence=" + r.dir.File("seq") +
                          " --max_frames=6 --out=" + out.File("o") + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(run.c_str()), 0);
  const Trajectory written = ReadTumTrajectory(out.File("o/trajectory.tum"));
  EXPECT_EQ(written.size(), 6u);
  EXPECT_GE(ReadTumTrajectory(out.File("o/keyframes.tum")).size(), 1u);
  const std::string eval = std::string(PDLVO_BIN_DIR) + "/pdlvo_eval --gt=" + r.dir.File("seq/groundtruth.tum") +
                           " --est=" + out.File("o/trajectory.tum") + " > /dev/null";
  EXPECT_EQ(std::system(eval.c_str()), 0);
  std::ifstream metrics(out.File("o/metrics.json"));
  const std::string text((std::istreambuf_iterator<char>(metrics)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"frames\": 6"), std::string::npos) << text;
  EXPECT_NE(text.find("\"ate_rmse_m\""), std::string::npos) << text;
  const std::string bad = std::string(PDLVO_BIN_DIR) + "/pdlvo_run --sequence=/nonexistent --out=" + out.File("b") +
                          " > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
}

TEST(Odometry, AKilledRunLeavesAValidTrajectory) {
  const Rendered& r = Campus();
  for (const std::string signal : {"KILL", "INT", "TERM"}) {
    testing::TempDir out;
    // The signal comes as soon as the first pose is written (at most after
    // 20 s), whatever the machine's load: a part of the 30 frames.
    const std::string trajectory = out.File("o/trajectory.tum");
    const std::string run = "(" + std::string(PDLVO_BIN_DIR) + "/pdlvo_run --sequence=" + r.dir.File("seq") +
                            " --out=" + out.File("o") + " > /dev/null 2>&1 & pid=$!; for i in $(seq 400); do grep -qv '^#' " +
                            trajectory + " 2> /dev/null && break; sleep 0.05; done; kill -" + signal +
                            " $pid; wait $pid) 2> /dev/null";
    std::system(run.c_str());
    ASSERT_TRUE(std::filesystem::exists(trajectory)) << run;
    const Trajectory written = ReadTumTrajectory(trajectory);  // throws if malformed
    EXPECT_GE(written.size(), 1u) << signal;
    EXPECT_LT(written.size(), 30u) << signal << ": the run was not interrupted";
    if (signal != "KILL") {
      // A clean stop still writes the summary outputs.
      EXPECT_TRUE(std::filesystem::exists(out.File("o/metrics.json")));
      EXPECT_TRUE(std::filesystem::exists(out.File("o/keyframes.tum")));
    }
  }
}

}  // namespace
}  // namespace pdlvo
