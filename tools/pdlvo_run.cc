// The odometry on a recorded sequence (or, without --sequence, on a built-in
// synthetic one).
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "common/errors.h"
#include "dataset_flags.h"
#include "odometry/odometry_config.h"
#include "odometry/run_session.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Default: a built-in campus_day sequence (60 frames at\n"
                            "half size, pdlvo format), rendered once into <out>/default_sequence.");
DEFINE_string(out, "pdlvo_out", "Output folder: trajectory.tum, keyframes.tum, map.pcd, trajectory.png, "
                                "metrics.json, timing.csv, config_effective.yaml.");
DEFINE_string(config, "", "YAML file of odometry options (schema: docs/tools.md, src/odometry/odometry_config.h). "
                          "Flags given on the command line override it.");
DEFINE_string(cameras, "all", "Cameras to use: all, or a list such as 4 (the forward camera alone).");
DEFINE_bool(cross_view, true, "Track with all keyframe-camera x current-camera pairs (false: same camera only).");
DEFINE_int32(start_frame, 0, "First frame (0-based position among the dataset's frames).");
DEFINE_int32(max_frames, -1, "At most this many frames (default: all).");
DEFINE_bool(ba, true, "Refine the keyframe window by bundle adjustment.");
DEFINE_int32(num_threads, 1, "Threads for the window bundle adjustment's evaluations (overrides ba.num_threads of\n"
                             "--config). 1 repeats a run bit for bit; more may part in the last digits.");
DEFINE_bool(sequential, false, "Everything on one thread in one order: read a frame, track it, refine the window,\n"
                               "then the next; with --num_threads=1 a run repeats bit for bit. Default: frames\n"
                               "are read ahead on a thread of their own and the window BA runs on another beside\n"
                               "tracking (config key mapping_thread).");
DEFINE_double(good_rmse_factor, 1.3, "Accept the first initial guess that tracks with an RMSE of at most this\n"
                                     "factor x the previous frame's; otherwise try the others, keep the lowest RMSE.");

namespace fs = std::filesystem;

namespace {

constexpr double kProgressPeriodS = 0.5;    // the progress line is redrawn at most this often

// Set by SIGINT/SIGTERM: the run finishes the current frame, writes its
// outputs and exits cleanly (a signal handler can only reach such a flag).
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void RequestStop(int) { stop_requested = 1; }

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string DefaultSequence(const std::string& out) {
  std::string dir = (fs::path(out) / "default_sequence").string();
  if (fs::exists(fs::path(dir) / "frames.csv") && fs::exists(fs::path(dir) / "meta.yaml")) return dir;
  const std::string scenario = (fs::path(PDLVO_DATA_DIR) / "scenarios" / "campus_day.yaml").string();
  std::fprintf(stderr, "pdlvo_run: no --sequence: rendering the built-in campus_day sequence into %s\n", dir.c_str());
  pdlvo::synthetic::SynthesisOptions options;
  options.frames = 60;
  options.scale = 0.5;
  options.image_format = pdlvo::ImageFormat::kPgm;  // read without decoding: the run's time is the odometry's
  options.progress = [](int done, int total) {
    std::fprintf(stderr, "\r  rendering frame %d/%d", done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
  // Rendered aside and moved in whole, so that an interrupted render is never
  // taken for the cached sequence.
  const std::string partial = dir + ".partial";
  fs::remove_all(partial);
  pdlvo::synthetic::SynthesizeSequence(pdlvo::synthetic::ReadScenarioYaml(scenario), partial, options);
  fs::remove_all(dir);
  fs::rename(partial, dir);
  return dir;
}

// `source` names where the list came from, for the error message.
void CheckCameras(const std::vector<int>& cameras, const pdlvo::Rig& rig, const std::string& source) {
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (cameras[i] < 0 || cameras[i] >= rig.num_cameras())
      throw pdlvo::InputError(source + ": " + std::to_string(cameras[i]) + " is not a camera of the rig (0.." +
                              std::to_string(rig.num_cameras() - 1) + ")");
    if (std::count(cameras.begin(), cameras.end(), cameras[i]) > 1)
      throw pdlvo::InputError(source + ": camera " + std::to_string(cameras[i]) + " is listed twice");
  }
}

// Built-in defaults, then --config, then the flags given on the command line.
pdlvo::OdometryOptions EffectiveOptions(const pdlvo::Rig& rig) {
  using pdlvo::tools::FlagWasGiven;
  pdlvo::OdometryOptions options =
      FLAGS_config.empty() ? pdlvo::OdometryOptions() : pdlvo::ReadOdometryConfig(FLAGS_config);
  CheckCameras(options.tracking.cameras, rig, FLAGS_config + ": tracking: key 'cameras'");
  if (FlagWasGiven("cameras")) {
    options.tracking.cameras.clear();
    if (FLAGS_cameras != "all") options.tracking.cameras = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
    CheckCameras(options.tracking.cameras, rig, "--cameras");
  }
  if (FlagWasGiven("cross_view")) options.tracking.cross_view = FLAGS_cross_view;
  if (FlagWasGiven("num_threads")) {
    if (FLAGS_num_threads < 1 || FLAGS_num_threads > 64)
      throw pdlvo::InputError("--num_threads must be between 1 and 64, not " + std::to_string(FLAGS_num_threads));
    options.ba.num_threads = FLAGS_num_threads;
  }
  if (FlagWasGiven("ba")) options.run_ba = FLAGS_ba;
  if (FlagWasGiven("sequential") || FLAGS_config.empty()) options.mapping_thread = !FLAGS_sequential;
  if (FlagWasGiven("good_rmse_factor")) {
    if (!(FLAGS_good_rmse_factor > 0.0) || !std::isfinite(FLAGS_good_rmse_factor))
      throw pdlvo::InputError("--good_rmse_factor must be positive");
    options.good_rmse_factor = FLAGS_good_rmse_factor;
  }
  return options;
}

// The progress line on stderr, redrawn in place at most every kProgressPeriodS.
class ProgressLine {
 public:
  explicit ProgressLine(int total) : total_(total), start_(std::chrono::steady_clock::now()) {}

  bool Due(int done) const { return done == total_ || !printed_ || Seconds(last_) >= kProgressPeriodS; }

  void Print(int done, int tracked, std::optional<double> ate_m) {
    char ate_text[64] = "";
    if (ate_m) std::snprintf(ate_text, sizeof(ate_text), ", ATE %.4f m", *ate_m);
    const double elapsed = Seconds(start_);
    std::fprintf(stderr, "\rpdlvo_run: frame %d/%d (%d tracked), %.1f frames/s, ETA %.0f s%s      ", done, total_,
                 tracked, done / elapsed, (total_ - done) * elapsed / done, ate_text);
    std::fflush(stderr);
    last_ = std::chrono::steady_clock::now();
    printed_ = true;
  }

 private:
  int total_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(&argc, &argv,
                           "pdlvo_run [--sequence=DIR [--format=auto|pdlvo|kitti|nclt]] [--out=DIR] [--config=FILE]\n"
                           "          [--cameras=all|0,2,..] [--cross_view=true|false] [--start_frame=N] [--max_frames=N]\n"
                           "          [--ba=true|false] [--sequential]\n"
                           "Runs the panoramic LiDAR-assisted direct odometry and writes, into --out: T_w_body\n"
                           "of every frame (trajectory.tum, flushed frame by frame), the keyframes (keyframes.tum),\n"
                           "their points in the world frame (map.pcd), a top view (trajectory.png), the figures\n"
                           "with the ATE and RPE when the sequence has ground truth (metrics.json), per-frame\n"
                           "timing (timing.csv) and every option used (config_effective.yaml, a valid --config).",
                           {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  pdlvo::tools::ReuseFreedMemory();
  return pdlvo::tools::RunTool("pdlvo_run", [] {
    fs::create_directories(FLAGS_out);
    const std::string sequence = FLAGS_sequence.empty() ? DefaultSequence(FLAGS_out) : FLAGS_sequence;
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(sequence);
    const pdlvo::Dataset& reader = *dataset;
    const pdlvo::OdometryOptions options = EffectiveOptions(reader.rig());
    if (FLAGS_start_frame < 0 || FLAGS_start_frame >= reader.num_frames())
      throw pdlvo::InputError("--start_frame must be within 0.." + std::to_string(reader.num_frames() - 1));
    const int end = FLAGS_max_frames > 0 ? std::min(reader.num_frames(), FLAGS_start_frame + FLAGS_max_frames)
                                         : reader.num_frames();
    pdlvo::tools::ReportDataset(reader, "pdlvo_run");
    const fs::path out(FLAGS_out);
    pdlvo::WriteOdometryConfig(options, (out / "config_effective.yaml").string(),
                               "Every option of a pdlvo_run; the same run again:\npdlvo_run --config=<this file> "
                               "--sequence=" + sequence + pdlvo::tools::GivenDatasetFlags() + " --start_frame=" + std::to_string(FLAGS_start_frame) +
                                   " --max_frames=" + std::to_string(end - FLAGS_start_frame));
    pdlvo::RunOptions run;
    run.out_dir = FLAGS_out;
    run.start_frame = FLAGS_start_frame;
    run.end_frame = end;
    run.read_ahead = FLAGS_sequential ? 0 : 2;
    run.stop_requested = [] { return stop_requested != 0; };
    run.report_fault = [](const std::string& text) { std::fprintf(stderr, "\rpdlvo_run: %s\n", text.c_str()); };
    ProgressLine progress(end - FLAGS_start_frame);
    run.progress = [&progress](const pdlvo::RunProgress& p) {
      if (progress.Due(p.done)) progress.Print(p.done, p.tracked, p.ate_m());
      if (p.done == p.total) std::fprintf(stderr, "\n");
    };
    std::signal(SIGINT, RequestStop);
    std::signal(SIGTERM, RequestStop);
    const pdlvo::RunSummary summary = pdlvo::RunOdometry(reader, options, run);
    if (summary.stopped) std::fprintf(stderr, "\npdlvo_run: stopped by a signal; the outputs are written\n");
    std::printf("pdlvo_run: %s", pdlvo::SummaryText(summary).c_str());
    std::printf("wrote %s: trajectory.tum, keyframes.tum, map.pcd (%zu points), trajectory.png, metrics.json, "
                "timing.csv, config_effective.yaml\n",
                FLAGS_out.c_str(), summary.map_points);
    return 0;
  });
}
