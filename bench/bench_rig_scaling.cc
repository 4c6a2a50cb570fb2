// How tracking one frame scales with the rig and the points: rings of 2, 5,
// 8 and 12 cameras (the same image size and points per camera) and 1000 to
// 8000 points on the 5-camera ring. Each rig renders two campus_day frames
// once (a few seconds) before timing; ms per tracked frame on one core.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "problems/tracking_problem.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"

namespace pdlvo {
namespace {

constexpr int kWidth = 616, kHeight = 808;  // the Ladybug3's upright images, halved
constexpr int kPointsPerCamera = 400;       // the default 2000 over 5 cameras

// N upright pinhole cameras looking out evenly around the body's z axis (frd
// body: x forward, z down), 10 cm from it and 53 cm above the body origin as
// the Ladybug3 of campus_day, each seeing 1.2 x its share of the horizon (at
// most 120 degrees), so neighbours overlap.
Rig RingRig(int n) {
  Rig rig;
  const double fov = std::min(1.2 * 2.0 * M_PI / n, 120.0 * M_PI / 180.0);
  const double f = 0.5 * kWidth / std::tan(0.5 * fov);
  for (int k = 0; k < n; ++k) {
    const double yaw = 2.0 * M_PI * k / n;
    const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0.0), down(0.0, 0.0, 1.0);
    Eigen::Matrix3d R_body_cam;
    R_body_cam << down.cross(forward), down, forward;
    Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();
    T_body_cam.linear() = R_body_cam;
    T_body_cam.translation() = 0.1 * forward + Eigen::Vector3d(0.0, 0.0, -0.53);
    RigCamera camera;
    camera.name = "ring" + std::to_string(k);
    camera.intrinsics = PinholeCamera{kWidth, kHeight, f, f, 0.5 * (kWidth - 1), 0.5 * (kHeight - 1)};
    camera.T_cam_body = T_body_cam.inverse();
    rig.cameras.push_back(camera);
  }
  return rig;
}

struct Frames {
  Rig rig;
  std::vector<ImagePyramid> keyframe, current;
  Frame keyframe_frame;
};

// Frames 4 and 5 of campus_day seen by RingRig(n), rendered once per n.
const Frames& RingFrames(int n) {
  static std::map<int, std::unique_ptr<Frames>> cache;
  std::unique_ptr<Frames>& frames = cache[n];
  if (frames) return *frames;
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("pdlvo_bench_rig_scaling_" + std::to_string(n))).string();
  std::filesystem::remove_all(dir);
  synthetic::Scenario scenario = synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml");
  const Rig lidar_rig = scenario.rig;
  scenario.rig = RingRig(n);
  scenario.rig.T_body_lidar = lidar_rig.T_body_lidar;
  synthetic::SynthesisOptions options;
  options.frames = 6;
  synthetic::SynthesizeSequence(scenario, dir, options);
  const SequenceReader reader(dir);
  frames = std::make_unique<Frames>();
  frames->rig = reader.rig();
  frames->keyframe_frame = reader.ReadFrame(4);
  frames->keyframe = BuildPyramids(frames->keyframe_frame.images, {});
  frames->current = BuildPyramids(reader.ReadFrame(5).images, {});
  std::filesystem::remove_all(dir);
  return *frames;
}

void Track(benchmark::State& state, int cameras, int points_total) {
  const Frames& f = RingFrames(cameras);
  SelectionOptions selection;
  selection.target_total = points_total;
  const std::vector<DepthPoint> points = SelectPoints(f.keyframe_frame.images, f.rig,
                                                      ProjectScan(f.keyframe_frame.scan, f.rig, {}), selection);
  Tracker tracker(f.rig, TrackingOptions());
  tracker.SetKeyframe(f.keyframe, points);
  TrackingResult r;
  for (auto _ : state) {
    r = tracker.Track(f.current, Eigen::Isometry3d::Identity());
    benchmark::DoNotOptimize(r);
  }
  // The pairs that took part (some residual at the finest level) of the
  // cameras x cameras possible.
  const int pairs = (r.pair_residuals.array() > 0).count();
  state.counters["cameras"] = cameras;
  state.counters["points"] = static_cast<double>(points.size());
  std::vector<int> per_camera(cameras, 0);
  for (const DepthPoint& p : points) ++per_camera[p.camera];
  state.counters["fewest_per_camera"] = *std::min_element(per_camera.begin(), per_camera.end());
  state.counters["blocks"] = r.residuals;
  state.counters["pairs_used"] = pairs;
  state.counters["pairs_all"] = cameras * cameras;
  state.counters["iterations"] = r.iterations;
  state.counters["success"] = r.success;
}

void BM_TrackRing(benchmark::State& state) {
  Track(state, static_cast<int>(state.range(0)), kPointsPerCamera * static_cast<int>(state.range(0)));
}
void BM_TrackPoints(benchmark::State& state) { Track(state, 5, static_cast<int>(state.range(0))); }
BENCHMARK(BM_TrackRing)->Arg(2)->Arg(5)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackPoints)->Arg(1000)->Arg(2000)->Arg(4000)->Arg(8000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pdlvo

BENCHMARK_MAIN();
