// Marginalisation keeps the information: a sliding window of 7 over 30
// keyframes, marginalising as it goes, ends (nearly) where one batch BA over
// all 30 keyframes ends.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>

#include "evaluation/trajectory_metrics.h"
#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "problems/window_ba.h"
#include "synthetic/synthesizer.h"
#include "testing/random_pose.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

constexpr int kKeyframes = 30;
constexpr int kWindow = 7;
constexpr int kPointsPerKeyframe = 250;  // the odometry's BA share

TEST(WindowBA, SlidingWindowWithMarginalizationMatchesOneBatch) {
  testing::TempDir dir;
  synthetic::SynthesisOptions synthesis;
  synthesis.frames = kKeyframes;
  synthesis.scale = 0.5;
  synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"),
                                dir.File("seq"), synthesis);
  const SequenceReader reader(dir.File("seq"));
  const Trajectory& truth = *reader.ground_truth();
  // Every frame a keyframe (0.28 m apart), ground truth perturbed by
  // 0.3 degrees / 3 cm (the first exact: the gauge of both problems).
  std::mt19937 rng(17);
  std::vector<WindowKeyframe> keyframes;
  for (int i = 0; i < kKeyframes; ++i) {
    const Frame f = reader.ReadFrame(i);
    WindowKeyframe k;
    k.id = i;
    Eigen::Isometry3d T = truth[i].T_w_b;
    if (i > 0)
      T = T * MakeIsometry(SO3ExpQuaternion(0.3 * M_PI / 180 * testing::RandomVector3(rng, 1.0).normalized()),
                           0.03 * testing::RandomVector3(rng, 1.0).normalized());
    k.T_w_b = PoseToVector(T);
    k.pyramids = BuildPyramids(f.images, {});
    SelectionOptions selection;
    selection.target_total = kPointsPerKeyframe;
    k.points = SelectPoints(f.images, reader.rig(), ProjectScan(f.scan, reader.rig(), {}), selection);
    keyframes.push_back(std::move(k));
  }
  const WindowBAOptions options;
  auto ate = [&](const std::map<int, Eigen::Isometry3d>& poses) {
    Trajectory gt, est;
    for (const auto& [id, T] : poses) {
      gt.push_back(truth[id]);
      est.push_back({truth[id].t, T});
    }
    return ComputeApe(gt, est, Alignment::kSE3).stats.rmse;
  };
  std::map<int, Eigen::Isometry3d> initial;
  for (const WindowKeyframe& k : keyframes) initial[k.id] = PoseFromArray(k.T_w_b.data());

  // Sliding: add, solve, marginalise (DSO's rule) beyond the window size; a
  // keyframe's result is its pose when it leaves (or at the end).
  std::map<int, Eigen::Isometry3d> sliding;
  WindowBA window(reader.rig(), options);
  for (const WindowKeyframe& k : keyframes) {
    window.AddKeyframe(k);
    if (window.keyframes().size() >= 2) window.Optimize();
    while (static_cast<int>(window.keyframes().size()) > kWindow) {
      const int id = window.KeyframeToMarginalize();
      sliding[id] = PoseFromArray(window.keyframe(id)->T_w_b.data());
      window.Marginalize(id);
    }
  }
  for (const WindowKeyframe& k : window.keyframes()) sliding[k.id] = PoseFromArray(k.T_w_b.data());

  // One batch over all keyframes.
  WindowBA batch(reader.rig(), options);
  for (const WindowKeyframe& k : keyframes) batch.AddKeyframe(k);
  batch.Optimize();
  std::map<int, Eigen::Isometry3d> batched;
  for (const WindowKeyframe& k : batch.keyframes()) batched[k.id] = PoseFromArray(k.T_w_b.data());

  const double ate_initial = ate(initial), ate_sliding = ate(sliding), ate_batch = ate(batched);
  std::printf("30 keyframes: ATE initial %.4f m, sliding window of %d %.4f m, one batch %.4f m\n", ate_initial,
              kWindow, ate_sliding, ate_batch);
  ASSERT_EQ(sliding.size(), static_cast<std::size_t>(kKeyframes));
  EXPECT_LT(ate_batch, 0.5 * ate_initial);  // the batch really solved the problem (measured: 2.8 -> 1.1 cm)
  EXPECT_LE(ate_sliding, 1.2 * ate_batch);  // and the window kept its information (measured: 1.01 vs 1.08 cm)
}

}  // namespace
}  // namespace pdlvo
