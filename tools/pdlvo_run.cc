// The odometry on a recorded sequence (or, without --sequence, on a built-in
// synthetic one).
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "core/errors.h"
#include "core/json_writer.h"
#include "core/trajectory_io.h"
#include "odometry/keyframe_map.h"
#include "odometry/odometry.h"
#include "odometry/odometry_config.h"
#include "odometry/trajectory_evaluation.h"
#include "odometry/trajectory_plot.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "dataset_flags.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Default: a built-in campus_day sequence (60 frames at\n"
                            "half size, pdlvo format), rendered once into <out>/default_sequence.");
DEFINE_string(out, "pdlvo_out", "Output folder: trajectory.tum, keyframes.tum, map.pcd, trajectory.png, "
                                "metrics.json, timing.csv, config_effective.yaml.");
DEFINE_string(config, "", "YAML file of odometry options (schema: README, src/odometry/odometry_config.h). "
                          "Flags given on the command line override it.");
DEFINE_string(cameras, "all", "Cameras to use: all, or a list such as 4 (the forward camera alone).");
DEFINE_bool(cross_view, true, "Track with all keyframe-camera x current-camera pairs (false: same camera only).");
DEFINE_int32(start_frame, 0, "First frame (0-based position among the dataset's frames).");
DEFINE_int32(max_frames, -1, "At most this many frames (default: all).");
DEFINE_bool(ba, true, "Refine the keyframe window by bundle adjustment.");
DEFINE_int32(num_threads, 1, "Threads for the window bundle adjustment's evaluations (overrides ba.num_threads of\n"
                             "--config). 1 repeats a run bit for bit; more may part in the last digits.");
DEFINE_double(good_rmse_factor, 1.3, "Accept the first initial guess that tracks with an RMSE of at most this\n"
                                     "factor x the previous frame's; otherwise try the others, keep the lowest RMSE.");

namespace fs = std::filesystem;

namespace {

constexpr double kRpeDeltaS = 1.0;          // RPE between poses this far apart (seconds)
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

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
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
  if (FlagWasGiven("good_rmse_factor")) {
    if (!(FLAGS_good_rmse_factor > 0.0) || !std::isfinite(FLAGS_good_rmse_factor))
      throw pdlvo::InputError("--good_rmse_factor must be positive");
    options.good_rmse_factor = FLAGS_good_rmse_factor;
  }
  return options;
}

// ", ATE 0.0123 m" while the ATE is defined, else "".
std::string AteText(const std::optional<pdlvo::AteEvaluation>& ate) {
  if (!ate) return "";
  char text[64];
  std::snprintf(text, sizeof(text), ", ATE %.4f m", ate->ape.stats.rmse);
  return text;
}

// The keyframe cues as timing.csv lists them; empty fields where none were measured.
std::string CuesColumns(const std::optional<pdlvo::KeyframeCues>& cues) {
  if (!cues) return ",,,";
  char text[128];
  std::snprintf(text, sizeof(text), "%.5f,%.5f,%.4f,%.4f", cues->flow_t, cues->flow_rt, cues->visible_fraction,
                cues->log_brightness);
  return text;
}

// Cameras as timing.csv lists them: "1;3".
std::string CameraList(const std::vector<int>& cameras) {
  std::string list;
  for (int c : cameras) list += (list.empty() ? "" : ";") + std::to_string(c);
  return list;
}

// The rig cameras without an image in `frame`.
std::string MissingCameras(const pdlvo::Frame& frame) {
  std::vector<int> missing;
  for (std::size_t c = 0; c < frame.images.size(); ++c)
    if (frame.images[c].empty()) missing.push_back(static_cast<int>(c));
  return CameraList(missing);
}

// The progress line on stderr, redrawn in place at most every kProgressPeriodS.
class ProgressLine {
 public:
  explicit ProgressLine(int total) : total_(total), start_(std::chrono::steady_clock::now()) {}

  bool Due(int done) const { return done == total_ || !printed_ || Seconds(last_) >= kProgressPeriodS; }

  void Print(int done, int tracked, const std::string& ate_text) {
    const double elapsed = Seconds(start_);
    std::fprintf(stderr, "\rpdlvo_run: frame %d/%d (%d tracked), %.1f frames/s, ETA %.0f s%s      ", done, total_,
                 tracked, done / elapsed, (total_ - done) * elapsed / done, ate_text.c_str());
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
                           "          [--ba=true|false]\n"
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
    pdlvo::Odometry odometry(reader.rig(), options);
    pdlvo::TumTrajectoryWriter trajectory_writer((out / "trajectory.tum").string());
    const std::string timing_path = (out / "timing.csv").string();
    std::FILE* timing = std::fopen(timing_path.c_str(), "w");
    if (timing == nullptr) throw pdlvo::FileError(timing_path, "cannot open for writing");
    std::fprintf(timing, "index,timestamp,tracked,keyframe,track_ms,frontend_ms,ba_ms,frame_ms,rmse,inlier_fraction,guess,"
                         "explained_variance,missing_cameras,dark_cameras,scan_points,read_ms,flow_t,flow_rt,visible_fraction,"
                         "log_brightness\n");
    const std::optional<pdlvo::Trajectory>& ground_truth = reader.ground_truth();
    pdlvo::Trajectory estimate;
    std::vector<double> track_ms, ba_ms, frame_ms, read_ms;
    int tracked = 0, frames_with_faults = 0;
    // Keyframes are written out as their poses become final: the odometry
    // keeps only the window, the run only the poses (for keyframes.tum, in
    // time order at the end).
    pdlvo::KeyframeMapWriter map_writer((out / "map.pcd").string());
    pdlvo::Trajectory keyframes;
    const auto write_keyframes = [&](const std::vector<pdlvo::Keyframe>& finished) {
      for (const pdlvo::Keyframe& k : finished) {
        map_writer.Add(k);
        keyframes.push_back({k.timestamp, k.T_w_b});
      }
    };
    ProgressLine progress(end - FLAGS_start_frame);
    const auto run_start = std::chrono::steady_clock::now();
    std::signal(SIGINT, RequestStop);
    std::signal(SIGTERM, RequestStop);
    for (int i = FLAGS_start_frame; i < end && !stop_requested; ++i) {
      // A missing or corrupt image or scan costs that image or scan, not the run.
      const auto read_start = std::chrono::steady_clock::now();
      const pdlvo::Frame frame = reader.ReadFrameTolerant(i);
      read_ms.push_back(1000.0 * Seconds(read_start));
      for (const std::string& fault : frame.faults)
        std::fprintf(stderr, "\rpdlvo_run: frame %d: %s; going on without it\n", frame.index, fault.c_str());
      frames_with_faults += !frame.faults.empty();
      const auto start = std::chrono::steady_clock::now();
      const pdlvo::FrameResult r = odometry.Process(frame);
      frame_ms.push_back(1000.0 * Seconds(start));
      if (r.track_ms > 0) track_ms.push_back(r.track_ms);
      if (r.ba_ms > 0) ba_ms.push_back(r.ba_ms);
      tracked += r.tracked;
      write_keyframes(odometry.TakeFinishedKeyframes());
      std::fprintf(timing, "%d,%.9f,%d,%d,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%d,%.4f,%s,%s,%zu,%.3f,%s\n", r.index,
                   r.timestamp, r.tracked ? 1 : 0, r.keyframe ? 1 : 0, r.track_ms, r.frontend_ms, r.ba_ms,
                   frame_ms.back(), r.tracking.rmse, r.tracking.inlier_fraction, r.tracking.guess,
                   r.tracking.explained_variance, MissingCameras(frame).c_str(), CameraList(r.dark_cameras).c_str(),
                   frame.scan.size(), read_ms.back(), CuesColumns(r.cues).c_str());
      std::fflush(timing);
      const pdlvo::StampedPose pose{r.timestamp, r.T_w_b};
      trajectory_writer.Append(pose);
      estimate.push_back(pose);
      const int done = static_cast<int>(estimate.size());
      if (progress.Due(done))
        progress.Print(done, tracked, ground_truth ? AteText(pdlvo::EvaluateAte(*ground_truth, estimate)) : "");
    }
    const double run_s = Seconds(run_start);
    std::fprintf(stderr, stop_requested ? "\npdlvo_run: stopped by a signal; writing the outputs\n" : "\n");
    std::fclose(timing);

    write_keyframes(odometry.Keyframes());
    std::sort(keyframes.begin(), keyframes.end(),
              [](const pdlvo::StampedPose& a, const pdlvo::StampedPose& b) { return a.t < b.t; });
    pdlvo::WriteTumTrajectory((out / "keyframes.tum").string(), keyframes);
    const std::size_t map_points = map_writer.Finish();
    const std::optional<pdlvo::AteEvaluation> ate =
        ground_truth ? pdlvo::EvaluateAte(*ground_truth, estimate) : std::nullopt;
    pdlvo::WriteTrajectoryPlot(estimate, ate ? &*ate : nullptr, (out / "trajectory.png").string());

    // Real-time factors (above 1 is faster than real time): the mean frame
    // interval against the odometry's work per frame, and N frames x the
    // interval against the wall time of the loop (reading and writing included).
    const double interval_s = estimate.size() >= 2 ? (estimate.back().t - estimate.front().t) / (estimate.size() - 1.0)
                                                   : std::numeric_limits<double>::quiet_NaN();
    const double duration_s = interval_s * estimate.size();
    double mean_ms = 0.0, mean_read_ms = 0.0;
    for (double ms : frame_ms) mean_ms += ms / frame_ms.size();
    for (double ms : read_ms) mean_read_ms += ms / read_ms.size();
    const double realtime_factor = 1000.0 * interval_s / mean_ms;
    pdlvo::JsonObjectWriter json;
    json.AddInteger("frames", static_cast<int64_t>(estimate.size()));
    json.AddInteger("tracked_frames", tracked);
    json.AddInteger("frames_with_faults", frames_with_faults);
    json.AddInteger("keyframes", static_cast<int64_t>(keyframes.size()));
    json.AddInteger("map_points", static_cast<int64_t>(map_points));
    json.AddNumber("path_length_m", pdlvo::PathLength(estimate));
    std::printf("pdlvo_run: %zu frames, %d tracked, %zu keyframes, %.1f ms per frame (tracking median %.1f ms, BA "
                "median %.1f ms), %.2f x real time; reading %.1f ms per frame, %.2f x real time with it\n",
                estimate.size(), tracked, keyframes.size(), mean_ms, Median(track_ms), Median(ba_ms), realtime_factor,
                mean_read_ms, duration_s / run_s);
    if (ate) {
      json.AddNumber("gt_path_length_m", ate->ape.path_length_m);
      json.AddNumber("ate_rmse_m", ate->ape.stats.rmse);
      json.AddNumber("ate_percent", ate->ape.rmse_percent);
      std::printf("ATE (SE(3) aligned): rmse %.4f m = %.3f%% of %.2f m", ate->ape.stats.rmse, ate->ape.rmse_percent,
                  ate->ape.path_length_m);
      if (const std::optional<pdlvo::RpeOverTime> rpe = pdlvo::EvaluateRpeOverTime(ate->poses, kRpeDeltaS)) {
        json.AddNumber("rpe_trans_rmse_m", rpe->rpe.stats.rmse);
        json.AddNumber("rpe_delta_s", rpe->delta_s);
        json.AddInteger("rpe_delta_frames", rpe->delta_frames);
        std::printf("; RPE over %g s (%d frames): rmse %.4f m", rpe->delta_s, rpe->delta_frames, rpe->rpe.stats.rmse);
      }
      std::printf("\n");
    } else if (ground_truth) {
      std::printf("ATE: not defined (fewer than 3 poses with ground truth, or all on a line)\n");
    }
    json.AddNumber("tracking_ms_median", Median(track_ms));
    json.AddNumber("ba_ms_median", Median(ba_ms));
    json.AddNumber("frame_ms_mean", mean_ms);
    json.AddNumber("realtime_factor", realtime_factor);
    json.AddNumber("read_ms_mean", mean_read_ms);
    json.AddNumber("wall_realtime_factor", duration_s / run_s);
    json.WriteFile((out / "metrics.json").string());
    std::printf("wrote %s: trajectory.tum, keyframes.tum, map.pcd (%zu points), trajectory.png, metrics.json, "
                "timing.csv, config_effective.yaml\n",
                FLAGS_out.c_str(), map_points);
    return 0;
  });
}
