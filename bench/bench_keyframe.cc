// What making a keyframe costs, piece by piece, on one core: the LiDAR scan
// projected into every camera, DSO-style point selection, the image
// pyramids, and the tracker taking the keyframe (its points' pattern
// intensities at every level). By default on a full-size campus_day frame
// (5 x 616x808, rendered once, a few seconds); --sequence=DIR [--frame=N]
// measures a recorded pdlvo sequence instead (e.g. a converted PandaSet).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "problems/tracking_problem.h"
#include "synthetic/synthesizer.h"

namespace pdlvo {

struct Setup {
  Rig rig;
  Frame frame;
  std::vector<std::vector<LidarProjection>> projections;
  std::vector<ImagePyramid> pyramids;
  std::vector<DepthPoint> points;
};


// The frame to measure: `frame` of the pdlvo sequence `sequence`, or of a
// campus_day render when `sequence` is empty.
Setup MakeSetup(const std::string& sequence, int frame) {
  Setup s;
  std::string dir = sequence;
  const bool render = dir.empty();
  if (render) {
    dir = (std::filesystem::temp_directory_path() / "pdlvo_bench_keyframe").string();
    std::filesystem::remove_all(dir);
    synthetic::SynthesisOptions options;
    options.frames = frame + 1;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"), dir,
                                  options);
  }
  const SequenceReader reader(dir);
  s.rig = reader.rig();
  s.frame = reader.ReadFrame(frame);
  s.projections = ProjectScan(s.frame.scan, s.rig, {});
  s.pyramids = BuildPyramids(s.frame.images, {});
  s.points = SelectPoints(s.frame.images, s.rig, s.projections, {});
  if (render) std::filesystem::remove_all(dir);
  return s;
}

void ProjectScanOf(benchmark::State& state, const Setup& s) {
  for (auto _ : state) benchmark::DoNotOptimize(ProjectScan(s.frame.scan, s.rig, {}));
  state.counters["scan_points"] = static_cast<double>(s.frame.scan.size());
}

void SelectPointsOf(benchmark::State& state, const Setup& s) {
  SelectionStats stats;
  for (auto _ : state) benchmark::DoNotOptimize(SelectPoints(s.frame.images, s.rig, s.projections, {}, &stats));
  int candidates = 0, projections = 0;
  for (int c : stats.candidates) candidates += c;
  for (const auto& p : s.projections) projections += static_cast<int>(p.size());
  state.counters["projections"] = projections;
  state.counters["candidates"] = candidates;
  state.counters["points"] = static_cast<double>(s.points.size());
}

void BuildPyramidsOf(benchmark::State& state, const Setup& s) {
  for (auto _ : state) benchmark::DoNotOptimize(BuildPyramids(s.frame.images, {}));
}

void TrackerSetKeyframeOf(benchmark::State& state, const Setup& s) {
  Tracker tracker(s.rig, TrackingOptions());
  for (auto _ : state) tracker.SetKeyframe(s.pyramids, s.points);
}

}  // namespace pdlvo

int main(int argc, char** argv) {
  // Our flags first; the rest go to Google Benchmark.
  std::string sequence;
  int frame = 4;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--sequence=", 11) == 0) {
      sequence = argv[i] + 11;
    } else if (std::strncmp(argv[i], "--frame=", 8) == 0) {
      char* end = nullptr;
      const long value = std::strtol(argv[i] + 8, &end, 10);
      if (end == argv[i] + 8 || *end != '\0' || value < 0 || value > 1000000) {
        std::fprintf(stderr, "pdlvo_bench_keyframe: error: --frame must be a frame number, not '%s'\n", argv[i] + 8);
        return 1;
      }
      frame = static_cast<int>(value);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 1;
  pdlvo::Setup setup;
  try {
    setup = pdlvo::MakeSetup(sequence, frame);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdlvo_bench_keyframe: error: %s\n", e.what());
    return 1;
  }
  const auto add = [&setup](const char* name, void (*run)(benchmark::State&, const pdlvo::Setup&)) {
    benchmark::RegisterBenchmark(name, [&setup, run](benchmark::State& state) { run(state, setup); })
        ->Unit(benchmark::kMillisecond);
  };
  add("BM_ProjectScan", pdlvo::ProjectScanOf);
  add("BM_SelectPoints", pdlvo::SelectPointsOf);
  add("BM_BuildPyramids", pdlvo::BuildPyramidsOf);
  add("BM_TrackerSetKeyframe", pdlvo::TrackerSetKeyframeOf);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
