// Time to track one frame against a keyframe at full size (5 x 616x808,
// default point count) on one core, analytic vs automatic derivatives.
// Renders two campus_day frames once (a few seconds) before timing.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <filesystem>
#include <string>

#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "problems/tracking_problem.h"
#include "synthetic/synthesizer.h"

namespace pdlvo {
namespace {

struct Setup {
  Setup() {
    const std::string dir = (std::filesystem::temp_directory_path() / "pdlvo_bench_tracking").string();
    std::filesystem::remove_all(dir);
    synthetic::SynthesisOptions options;
    options.frames = 6;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"), dir,
                                  options);
    const SequenceReader reader(dir);
    rig = reader.rig();
    const Frame kf = reader.ReadFrame(4), cur = reader.ReadFrame(5);
    keyframe = BuildPyramids(kf.images, {});
    current = BuildPyramids(cur.images, {});
    points = SelectPoints(kf.images, rig, ProjectScan(kf.scan, rig, {}), {});
    std::filesystem::remove_all(dir);
  }
  Rig rig;
  std::vector<ImagePyramid> keyframe, current;
  std::vector<DepthPoint> points;
};

const Setup& TheSetup() {
  static const Setup setup;
  return setup;
}

void Run(benchmark::State& state, bool analytic, bool cross_view, const std::string& pattern_warp = "cross_view") {
  const Setup& s = TheSetup();
  TrackingOptions options;
  options.analytic = analytic;
  options.cross_view = cross_view;
  options.pattern_warp = pattern_warp;
  Tracker tracker(s.rig, options);
  tracker.SetKeyframe(s.keyframe, s.points);
  TrackingResult r;
  const auto minor_faults = [] {
    rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_minflt;
  };
  const long faults_before = minor_faults();
  for (auto _ : state) {
    r = tracker.Track(s.current, Eigen::Isometry3d::Identity());
    benchmark::DoNotOptimize(r);
  }
  // Page faults per track: fresh memory written on the hot path shows here.
  state.counters["page_faults"] = static_cast<double>(minor_faults() - faults_before) / state.iterations();
  state.counters["iterations"] = r.iterations;
  state.counters["blocks"] = r.residuals;
  state.counters["success"] = r.success;
  // Where the time goes: milliseconds and iterations per pyramid level, and
  // the phases summed over the levels (of the last track).
  TrackingLevelStats sum;
  for (const TrackingLevelStats& level : r.levels) {
    state.counters["ms_L" + std::to_string(level.level)] = level.time_ms;
    state.counters["it_L" + std::to_string(level.level)] = level.iterations;
    state.counters["blocks_L" + std::to_string(level.level)] = level.residuals;
    const std::string L = std::to_string(level.level);
    state.counters["sel_L" + L] = level.select_ms;
    state.counters["bri_L" + L] = level.brightness_ms;
    state.counters["bld_L" + L] = level.build_ms;
    state.counters["ev_L" + L] = level.evaluate_ms;
    state.counters["oth_L" + L] = level.solver_other_ms + level.linear_solve_ms;
    sum.time_ms += level.time_ms;
    sum.select_ms += level.select_ms;
    sum.brightness_ms += level.brightness_ms;
    sum.build_ms += level.build_ms;
    sum.evaluate_ms += level.evaluate_ms;
    sum.linear_solve_ms += level.linear_solve_ms;
    sum.solver_other_ms += level.solver_other_ms;
  }
  state.counters["select_ms"] = sum.select_ms;
  state.counters["brightness_ms"] = sum.brightness_ms;
  state.counters["build_ms"] = sum.build_ms;
  state.counters["evaluate_ms"] = sum.evaluate_ms;
  state.counters["linear_ms"] = sum.linear_solve_ms;
  state.counters["ceres_other_ms"] = sum.solver_other_ms;
  state.counters["statistics_ms"] = sum.time_ms - sum.select_ms - sum.brightness_ms - sum.build_ms -
                                    sum.evaluate_ms - sum.linear_solve_ms - sum.solver_other_ms;
}

void BM_TrackAnalytic(benchmark::State& s) { Run(s, true, true); }
void BM_TrackAutodiff(benchmark::State& s) { Run(s, false, true); }
void BM_TrackAnalyticSameViewOnly(benchmark::State& s) { Run(s, true, false); }
// The cross-view patterns shifted unchanged, as DSO does: what the warp costs.
void BM_TrackAnalyticUnwarped(benchmark::State& s) { Run(s, true, true, "none"); }
BENCHMARK(BM_TrackAnalytic)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackAutodiff)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackAnalyticSameViewOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackAnalyticUnwarped)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pdlvo

BENCHMARK_MAIN();
