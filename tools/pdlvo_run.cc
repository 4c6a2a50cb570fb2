// The odometry on a recorded sequence (or, without --sequence, on a built-in
// synthetic one).
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "core/errors.h"
#include "core/json_writer.h"
#include "core/trajectory_association.h"
#include "core/trajectory_io.h"
#include "core/trajectory_metrics.h"
#include "odometry/odometry.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "dataset_flags.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Default: a built-in campus_day sequence (60 frames at\n"
                            "half size, pdlvo format), rendered once into <out>/default_sequence.");
DEFINE_string(out, "pdlvo_out", "Output folder: trajectory.tum, keyframes.tum, metrics.json, timing.csv.");
DEFINE_string(cameras, "all", "Cameras to use: all, or a list such as 4 (the forward camera alone).");
DEFINE_bool(cross_view, true, "Track with all keyframe-camera x current-camera pairs (false: same camera only).");
DEFINE_int32(start_frame, 0, "First frame (0-based position among the dataset's frames).");
DEFINE_int32(max_frames, -1, "At most this many frames (default: all).");
DEFINE_bool(ba, true, "Refine the keyframe window by bundle adjustment.");
DEFINE_double(good_rmse_factor, 1.3, "Accept the first initial guess that tracks with an RMSE of at most this\n"
                                     "factor x the previous frame's; otherwise try the others, keep the lowest RMSE.");

namespace fs = std::filesystem;

namespace {

// Set by SIGINT/SIGTERM: the run finishes the current frame, writes its
// outputs and exits cleanly (a signal handler can only reach such a flag).
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void RequestStop(int) { stop_requested = 1; }

std::string DefaultSequence(const std::string& out) {
  const std::string dir = (fs::path(out) / "default_sequence").string();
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
  fs::remove_all(dir);
  pdlvo::synthetic::SynthesizeSequence(pdlvo::synthetic::ReadScenarioYaml(scenario), dir, options);
  return dir;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(&argc, &argv,
                           "pdlvo_run [--sequence=DIR [--format=auto|pdlvo|kitti|nclt]] [--out=DIR] [--cameras=all|0,2,..]\n"
                           "          [--cross_view=true|false] [--start_frame=N] [--max_frames=N] [--ba=true|false]\n"
                           "Runs the panoramic LiDAR-assisted direct odometry and writes T_w_body of every frame to\n"
                           "<out>/trajectory.tum (flushed frame by frame), the keyframes to keyframes.tum and the\n"
                           "figures (with the ATE when the sequence has ground truth) to metrics.json.",
                           {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  return pdlvo::tools::RunTool("pdlvo_run", [] {
    fs::create_directories(FLAGS_out);
    const std::string sequence = FLAGS_sequence.empty() ? DefaultSequence(FLAGS_out) : FLAGS_sequence;
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(sequence, "pdlvo_run");
    const pdlvo::Dataset& reader = *dataset;
    pdlvo::OdometryOptions options;
    options.tracking.cross_view = FLAGS_cross_view;
    options.run_ba = FLAGS_ba;
    options.good_rmse_factor = FLAGS_good_rmse_factor;
    if (FLAGS_cameras != "all") {
      options.tracking.cameras = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
      for (int c : options.tracking.cameras)
        if (c < 0 || c >= reader.rig().num_cameras())
          throw pdlvo::InputError("--cameras: " + std::to_string(c) + " is not a camera of the rig");
    }
    if (FLAGS_start_frame < 0 || FLAGS_start_frame >= reader.num_frames())
      throw pdlvo::InputError("--start_frame must be within 0.." + std::to_string(reader.num_frames() - 1));
    const int end = FLAGS_max_frames > 0 ? std::min(reader.num_frames(), FLAGS_start_frame + FLAGS_max_frames)
                                         : reader.num_frames();
    pdlvo::Odometry odometry(reader.rig(), options);
    pdlvo::TumTrajectoryWriter trajectory_writer((fs::path(FLAGS_out) / "trajectory.tum").string());
    const std::string timing_path = (fs::path(FLAGS_out) / "timing.csv").string();
    std::FILE* timing = std::fopen(timing_path.c_str(), "w");
    if (timing == nullptr) throw pdlvo::FileError(timing_path, "cannot open for writing");
    std::fprintf(timing, "index,timestamp,tracked,keyframe,track_ms,frontend_ms,ba_ms,frame_ms,rmse,inlier_fraction,guess\n");
    pdlvo::Trajectory estimate;
    std::vector<double> track_ms, ba_ms, frame_ms;
    int tracked = 0;
    const auto run_start = std::chrono::steady_clock::now();
    std::signal(SIGINT, RequestStop);
    std::signal(SIGTERM, RequestStop);
    for (int i = FLAGS_start_frame; i < end && !stop_requested; ++i) {
      const pdlvo::Frame frame = reader.ReadFrame(i);
      const auto start = std::chrono::steady_clock::now();
      const pdlvo::FrameResult r = odometry.Process(frame);
      frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      if (r.track_ms > 0) track_ms.push_back(r.track_ms);
      if (r.ba_ms > 0) ba_ms.push_back(r.ba_ms);
      tracked += r.tracked;
      std::fprintf(timing, "%d,%.9f,%d,%d,%.3f,%.3f,%.3f,%.3f,%.4f,%.4f,%d\n", r.index, r.timestamp, r.tracked ? 1 : 0,
                   r.keyframe ? 1 : 0, r.track_ms, r.frontend_ms, r.ba_ms, frame_ms.back(), r.tracking.rmse,
                   r.tracking.inlier_fraction, r.tracking.guess);
      std::fflush(timing);
      const pdlvo::StampedPose pose{r.timestamp, r.T_w_b};
      trajectory_writer.Append(pose);
      estimate.push_back(pose);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
      const int done = i - FLAGS_start_frame + 1, total = end - FLAGS_start_frame;
      std::fprintf(stderr, "\rpdlvo_run: frame %d/%d, %.1f frames/s, ETA %.0f s%s   ", done, total, done / elapsed,
                   (total - done) * elapsed / done, r.tracked ? "" : " (lost)");
    }
    std::fprintf(stderr, stop_requested ? "\npdlvo_run: stopped by a signal; writing the outputs\n" : "\n");
    std::fclose(timing);
    pdlvo::Trajectory keyframes;
    for (const pdlvo::KeyframePose& k : odometry.Keyframes()) keyframes.push_back({k.timestamp, k.T_w_b});
    std::sort(keyframes.begin(), keyframes.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
    pdlvo::WriteTumTrajectory((fs::path(FLAGS_out) / "keyframes.tum").string(), keyframes);

    pdlvo::JsonObjectWriter json;
    json.AddInteger("frames", static_cast<int64_t>(estimate.size()));
    json.AddInteger("tracked_frames", tracked);
    json.AddInteger("keyframes", static_cast<int64_t>(keyframes.size()));
    double mean_ms = 0.0;
    for (double ms : frame_ms) mean_ms += ms / frame_ms.size();
    std::printf("frames %zu, tracked %d, keyframes %zu, %.1f ms per frame (tracking median %.1f ms, BA median %.1f ms)\n",
                estimate.size(), tracked, keyframes.size(), mean_ms, Median(track_ms), Median(ba_ms));
    if (reader.ground_truth() && estimate.size() >= 3) {
      const auto pairs = pdlvo::SelectPairs(*reader.ground_truth(), estimate,
                                            pdlvo::AssociateByTime(*reader.ground_truth(), estimate));
      const pdlvo::ApeResult ape = pdlvo::ComputeApe(pairs.ref, pairs.est, pdlvo::Alignment::kSE3);
      std::printf("ATE (SE(3) aligned): rmse %.4f m = %.3f%% of %.2f m\n", ape.stats.rmse, ape.rmse_percent,
                  ape.path_length_m);
      json.AddNumber("path_length_m", ape.path_length_m);
      json.AddNumber("ate_rmse_m", ape.stats.rmse);
      json.AddNumber("ate_percent", ape.rmse_percent);
    }
    json.AddNumber("tracking_ms_median", Median(track_ms));
    json.AddNumber("ba_ms_median", Median(ba_ms));
    json.AddNumber("frame_ms_mean", mean_ms);
    json.WriteFile((fs::path(FLAGS_out) / "metrics.json").string());
    std::printf("wrote %s/trajectory.tum, keyframes.tum, metrics.json\n", FLAGS_out.c_str());
    return 0;
  });
}
