// One window optimisation (7 keyframes at full size, 1500 points for the
// window as DSO uses) from a tracked start (ground truth perturbed by 0.1
// degrees / 1 cm), and one marginalisation, on one core; the counters give
// the worst keyframe error to ground truth after the solve. Renders 13
// campus_day frames once before timing.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <utility>

#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "odometry/odometry.h"
#include "problems/window_ba.h"
#include "synthetic/synthesizer.h"

namespace pdlvo {
namespace {

constexpr int kKeyframes = 7;
constexpr int kWindowPoints = 1500;

struct Setup {
  Setup() {
    const std::string dir = (std::filesystem::temp_directory_path() / "pdlvo_bench_ba").string();
    std::filesystem::remove_all(dir);
    synthetic::SynthesisOptions options;
    options.frames = 2 * kKeyframes - 1;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"), dir,
                                  options);
    const SequenceReader reader(dir);
    rig = reader.rig();
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    for (int i = 0; i < kKeyframes; ++i) {
      const Frame f = reader.ReadFrame(2 * i);
      WindowKeyframe k;
      k.id = 2 * i;
      Eigen::Isometry3d T = (*reader.ground_truth())[2 * i].T_w_b;
      if (i > 0) {
        T = T * MakeIsometry(SO3ExpQuaternion(0.1 * M_PI / 180 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized()),
                             0.01 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
      }
      k.T_w_b = PoseToVector(T);
      truth.push_back((*reader.ground_truth())[2 * i].T_w_b);
      k.pyramids = BuildPyramids(f.images, {});
      SelectionOptions selection;
      selection.target_total = kWindowPoints / kKeyframes;
      k.points = SelectPoints(f.images, rig, ProjectScan(f.scan, rig, {}), selection);
      keyframes.push_back(std::move(k));
    }
    std::filesystem::remove_all(dir);
  }
  WindowBA MakeWindow(const WindowBAOptions& options = {}) const {
    WindowBA ba(rig, options);
    for (const WindowKeyframe& k : keyframes) ba.AddKeyframe(k);
    return ba;
  }
  // Worst error of the keyframes relative to the first (the gauge), metres and degrees.
  std::pair<double, double> WorstError(const WindowBA& ba) const {
    double trans = 0.0, rot = 0.0;
    const Eigen::Isometry3d first = PoseFromArray(ba.keyframes().front().T_w_b.data());
    for (std::size_t i = 0; i < ba.keyframes().size(); ++i) {
      const Eigen::Isometry3d est = first.inverse() * PoseFromArray(ba.keyframes()[i].T_w_b.data());
      const Eigen::Isometry3d d = (truth.front().inverse() * truth[i]).inverse() * est;
      trans = std::max(trans, d.translation().norm());
      rot = std::max(rot, SO3Log(Eigen::Matrix3d(d.linear())).norm() * 180.0 / M_PI);
    }
    return {trans, rot};
  }
  Rig rig;
  std::vector<WindowKeyframe> keyframes;
  std::vector<Eigen::Isometry3d> truth;  // T_w_b of each keyframe
};

const Setup& TheSetup() {
  static const Setup setup;
  return setup;
}

void RunWindowSolve(benchmark::State& state, const WindowBAOptions& options) {
  const Setup& s = TheSetup();
  WindowBAStats stats;
  std::pair<double, double> error;
  for (auto _ : state) {
    state.PauseTiming();
    WindowBA ba = s.MakeWindow(options);
    state.ResumeTiming();
    stats = ba.Optimize();
    state.PauseTiming();
    error = s.WorstError(ba);
    state.ResumeTiming();
  }
  state.counters["worst_err_mm"] = 1000.0 * error.first;
  state.counters["worst_err_mdeg"] = 1000.0 * error.second;
  state.counters["blocks"] = stats.residuals;
  state.counters["iterations"] = stats.iterations;
  state.counters["build_ms"] = stats.build_ms;
  state.counters["solve_ms"] = stats.solve_ms;
}

// The window solve the odometry runs at every keyframe (OdometryOptions).
void BM_WindowSolveAsInOdometry(benchmark::State& state) { RunWindowSolve(state, OdometryOptions().ba); }
// The same with the patterns shifted unchanged: what warping them costs.
void BM_WindowSolveAsInOdometryUnwarped(benchmark::State& state) {
  WindowBAOptions options = OdometryOptions().ba;
  options.pattern_warp = "none";
  RunWindowSolve(state, options);
}

// The standalone defaults (pdlvo_ba): coarse to fine over 3 levels, for
// starts far from the solution.
void BM_WindowSolveStandaloneDefaults(benchmark::State& state) { RunWindowSolve(state, WindowBAOptions()); }

// From a tracked start the coarse levels add little: the finest level alone,
// with (iteration cap per solve, selections) as the arguments.
void BM_WindowSolveFinestLevel(benchmark::State& state) {
  WindowBAOptions options;
  options.max_levels = 1;
  options.iterations_per_level = static_cast<int>(state.range(0));
  options.reselections = static_cast<int>(state.range(1));
  RunWindowSolve(state, options);
}

void BM_Marginalize(benchmark::State& state) {
  const Setup& s = TheSetup();
  for (auto _ : state) {
    state.PauseTiming();
    WindowBA ba = s.MakeWindow();
    ba.Optimize();
    state.ResumeTiming();
    benchmark::DoNotOptimize(ba.Marginalize(ba.keyframes().front().id));
  }
}

// Each iteration needs a solved window first (untimed, about a second).
BENCHMARK(BM_WindowSolveAsInOdometry)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_WindowSolveAsInOdometryUnwarped)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_WindowSolveStandaloneDefaults)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_WindowSolveFinestLevel)->Unit(benchmark::kMillisecond)->Iterations(5)->Args({10, 2})->Args({5, 2})->Args({10, 1})->Args({6, 1});
BENCHMARK(BM_Marginalize)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
}  // namespace pdlvo

BENCHMARK_MAIN();
