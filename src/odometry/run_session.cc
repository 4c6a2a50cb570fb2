#include "odometry/run_session.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "common/errors.h"
#include "common/json_writer.h"
#include "io/trajectory_io.h"
#include "odometry/frame_read_ahead.h"
#include "odometry/keyframe_map.h"
#include "odometry/trajectory_plot.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;

constexpr double kRpeDeltaS = 1.0;  // RPE between poses this far apart (seconds)

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double Mean(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x / v.size();
  return mean;
}

// The keyframe cues as timing.csv lists them; empty fields where none were measured.
std::string CuesColumns(const std::optional<KeyframeCues>& cues) {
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
std::string MissingCameras(const Frame& frame) {
  std::vector<int> missing;
  for (std::size_t c = 0; c < frame.images.size(); ++c)
    if (frame.images[c].empty()) missing.push_back(static_cast<int>(c));
  return CameraList(missing);
}

// timing.csv, a line per frame, flushed as it is written.
class TimingWriter {
 public:
  explicit TimingWriter(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
    if (file_ == nullptr) throw FileError(path, "cannot open for writing");
    std::fprintf(file_, "index,timestamp,tracked,keyframe,track_ms,frontend_ms,ba_ms,frame_ms,rmse,inlier_fraction,"
                        "guess,explained_variance,missing_cameras,dark_cameras,scan_points,read_ms,flow_t,flow_rt,"
                        "visible_fraction,log_brightness\n");
  }
  ~TimingWriter() { std::fclose(file_); }
  TimingWriter(const TimingWriter&) = delete;
  TimingWriter& operator=(const TimingWriter&) = delete;

  void Append(const FrameResult& r, const Frame& frame, double frame_ms, double read_ms) {
    std::fprintf(file_, "%d,%.9f,%d,%d,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%d,%.4f,%s,%s,%zu,%.3f,%s\n", r.index,
                 r.timestamp, r.tracked ? 1 : 0, r.keyframe ? 1 : 0, r.track_ms, r.frontend_ms, r.ba_ms, frame_ms,
                 r.tracking.rmse, r.tracking.inlier_fraction, r.tracking.guess, r.tracking.explained_variance,
                 MissingCameras(frame).c_str(), CameraList(r.dark_cameras).c_str(), frame.scan.size(), read_ms,
                 CuesColumns(r.cues).c_str());
    if (std::fflush(file_) != 0) throw FileError(path_, "cannot write");
  }

 private:
  std::string path_;
  std::FILE* file_;
};

// map.pcd and keyframes.tum: keyframes are written out as their poses become
// final; the odometry keeps only the window, this only the poses (for
// keyframes.tum, in time order at the end).
class KeyframeOutputs {
 public:
  explicit KeyframeOutputs(const fs::path& out) : out_(out), map_((out / "map.pcd").string()) {}

  void Add(const std::vector<Keyframe>& finished) {
    for (const Keyframe& k : finished) {
      map_.Add(k);
      poses_.push_back({k.timestamp, k.T_w_b});
    }
  }

  // Writes keyframes.tum, closes map.pcd; returns (keyframes, map points).
  std::pair<int, std::size_t> Finish() {
    std::sort(poses_.begin(), poses_.end(), [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
    WriteTumTrajectory((out_ / "keyframes.tum").string(), poses_);
    return {static_cast<int>(poses_.size()), map_.Finish()};
  }

 private:
  fs::path out_;
  KeyframeMapWriter map_;
  Trajectory poses_;
};

void WriteMetrics(const RunSummary& s, const std::string& path) {
  JsonObjectWriter json;
  json.AddInteger("frames", s.frames);
  json.AddInteger("tracked_frames", s.tracked);
  json.AddInteger("frames_with_faults", s.frames_with_faults);
  json.AddInteger("keyframes", s.keyframes);
  json.AddInteger("map_points", static_cast<int64_t>(s.map_points));
  json.AddNumber("path_length_m", s.path_length_m);
  if (s.ate) {
    json.AddNumber("gt_path_length_m", s.ate->ape.path_length_m);
    json.AddNumber("ate_rmse_m", s.ate->ape.stats.rmse);
    json.AddNumber("ate_percent", s.ate->ape.rmse_percent);
  }
  if (s.rpe) {
    json.AddNumber("rpe_trans_rmse_m", s.rpe->rpe.stats.rmse);
    json.AddNumber("rpe_delta_s", s.rpe->delta_s);
    json.AddInteger("rpe_delta_frames", s.rpe->delta_frames);
  }
  json.AddNumber("tracking_ms_median", s.tracking_ms_median);
  json.AddNumber("ba_ms_median", s.ba_ms_median);
  json.AddNumber("frame_ms_mean", s.frame_ms_mean);
  json.AddNumber("realtime_factor", s.realtime_factor);
  json.AddNumber("read_ms_mean", s.read_ms_mean);
  json.AddNumber("wall_ms_per_frame", s.wall_ms_per_frame);
  json.AddNumber("wall_realtime_factor", s.wall_realtime_factor);
  json.WriteFile(path);
}

}  // namespace

RunSummary RunOdometry(const Dataset& dataset, const OdometryOptions& odometry_options, const RunOptions& options) {
  const int end = options.end_frame < 0 ? dataset.num_frames() : std::min(options.end_frame, dataset.num_frames());
  if (options.start_frame < 0 || options.start_frame >= end)
    throw InputError("the first frame must be within 0.." + std::to_string(end - 1) + ", not " +
                     std::to_string(options.start_frame));
  const fs::path out(options.out_dir);
  const std::optional<Trajectory>& ground_truth = dataset.ground_truth();
  Odometry odometry(dataset.rig(), odometry_options);
  TumTrajectoryWriter trajectory_writer((out / "trajectory.tum").string());
  TimingWriter timing((out / "timing.csv").string());
  KeyframeOutputs keyframes(out);

  RunSummary summary;
  Trajectory estimate;
  std::vector<double> track_ms, ba_ms, frame_ms, read_ms;
  int done = 0;
  // A frame's pose is written once final: at once in one thread, once the
  // window BA has refined its keyframe with the mapping thread.
  const auto write_final_poses = [&] {
    for (const StampedPose& pose : odometry.TakeFinalPoses()) {
      trajectory_writer.Append(pose);
      estimate.push_back(pose);
    }
  };
  const auto run_start = std::chrono::steady_clock::now();
  {
    FrameReadAhead frames(dataset, options.start_frame, end, options.read_ahead);
    while (std::optional<ReadFrame> read = frames.Next()) {
      const Frame& frame = read->frame;
      for (const std::string& fault : frame.faults) {
        const std::string text = "frame " + std::to_string(frame.index) + ": " + fault + "; going on without it";
        if (options.report_fault)
          options.report_fault(text);
        else
          std::fprintf(stderr, "%s\n", text.c_str());
      }
      summary.frames_with_faults += !frame.faults.empty();
      const auto start = std::chrono::steady_clock::now();
      const FrameResult r = odometry.Process(frame);
      frame_ms.push_back(1000.0 * Seconds(start));
      read_ms.push_back(read->read_ms);
      if (r.track_ms > 0) track_ms.push_back(r.track_ms);
      if (r.ba_ms > 0) ba_ms.push_back(r.ba_ms);
      summary.tracked += r.tracked;
      keyframes.Add(odometry.TakeFinishedKeyframes());
      timing.Append(r, frame, frame_ms.back(), read->read_ms);
      write_final_poses();
      ++done;
      if (options.progress) {
        const auto ate_m = [&]() -> std::optional<double> {
          if (!ground_truth) return std::nullopt;
          const std::optional<AteEvaluation> ate = EvaluateAte(*ground_truth, estimate);
          return ate ? std::optional<double>(ate->ape.stats.rmse) : std::nullopt;
        };
        options.progress({done, end - options.start_frame, summary.tracked, ate_m});
      }
      if (options.stop_requested && options.stop_requested()) {
        summary.stopped = done < end - options.start_frame;
        break;
      }
    }
  }
  odometry.FinishMapping();
  write_final_poses();
  const double run_s = Seconds(run_start);
  keyframes.Add(odometry.TakeFinishedKeyframes());
  keyframes.Add(odometry.Keyframes());
  std::tie(summary.keyframes, summary.map_points) = keyframes.Finish();

  summary.frames = done;
  summary.path_length_m = PathLength(estimate);
  summary.frame_ms_mean = Mean(frame_ms);
  summary.read_ms_mean = Mean(read_ms);
  summary.wall_ms_per_frame = summary.frames > 0 ? 1000.0 * run_s / summary.frames : 0.0;
  summary.tracking_ms_median = Median(track_ms);
  summary.ba_ms_median = Median(ba_ms);
  // Real-time factors (above 1 is faster than real time): the mean frame
  // interval against the odometry's work per frame and against the wall time.
  const double interval_ms = estimate.size() >= 2
                                 ? 1000.0 * (estimate.back().t - estimate.front().t) / (estimate.size() - 1.0)
                                 : std::numeric_limits<double>::quiet_NaN();
  summary.realtime_factor = interval_ms / summary.frame_ms_mean;
  summary.wall_realtime_factor = interval_ms / summary.wall_ms_per_frame;
  summary.has_ground_truth = ground_truth.has_value();
  if (ground_truth) summary.ate = EvaluateAte(*ground_truth, estimate);
  if (summary.ate) summary.rpe = EvaluateRpeOverTime(summary.ate->poses, kRpeDeltaS);
  WriteTrajectoryPlot(estimate, summary.ate ? &*summary.ate : nullptr, (out / "trajectory.png").string());
  WriteMetrics(summary, (out / "metrics.json").string());
  return summary;
}

std::string SummaryText(const RunSummary& s) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "%d frames, %d tracked, %d keyframes, %.1f ms per frame (tracking median %.1f ms, BA median %.1f ms), "
                "%.2f x real time; reading %.1f ms per frame; wall clock %.1f ms per frame, %.2f x real time\n",
                s.frames, s.tracked, s.keyframes, s.frame_ms_mean, s.tracking_ms_median, s.ba_ms_median,
                s.realtime_factor, s.read_ms_mean, s.wall_ms_per_frame, s.wall_realtime_factor);
  std::string text = line;
  if (s.ate) {
    std::snprintf(line, sizeof(line), "ATE (SE(3) aligned): rmse %.4f m = %.3f%% of %.2f m", s.ate->ape.stats.rmse,
                  s.ate->ape.rmse_percent, s.ate->ape.path_length_m);
    text += line;
    if (s.rpe) {
      std::snprintf(line, sizeof(line), "; RPE over %g s (%d frames): rmse %.4f m", s.rpe->delta_s,
                    s.rpe->delta_frames, s.rpe->rpe.stats.rmse);
      text += line;
    }
    text += "\n";
  } else if (s.has_ground_truth) {
    text += "ATE: not defined (fewer than 3 poses with ground truth, or all on a line)\n";
  }
  return text;
}

}  // namespace pdlvo
