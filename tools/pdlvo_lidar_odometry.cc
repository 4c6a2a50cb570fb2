// pdlvo_lidar_odometry: a LiDAR-only reference trajectory (scan-to-local-map
// registration with PCL), independent of the visual odometry, to compare with
// it where a sequence has no ground truth.
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "common/errors.h"
#include "common/json_writer.h"
#include "dataset_flags.h"
#include "io/trajectory_io.h"
#include "lidar_reference/lidar_odometry.h"
#include "odometry/trajectory_evaluation.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Required.");
DEFINE_string(out, "", "Output trajectory: T_w_body of every frame, TUM, flushed frame by frame. Required.");
DEFINE_string(json, "", "If set, also write the summary as a JSON object to this file.");
DEFINE_string(frames_csv, "",
              "If set, also write one line per frame: index, t, converged, keyframe, fitness (m^2), scan_points "
              "(after cropping and voxel filtering), registered_points (without the moving ones), map_points.");
DEFINE_string(method, "gicp", "Scan-to-map registration: gicp (PCL's generalized ICP) or ndt.");
DEFINE_double(voxel_m, 0.25, "Voxel size (m) of the filtered scans that are registered.");
DEFINE_double(map_voxel_m, 0.25, "Voxel size (m) of the local map.");
DEFINE_int32(map_keyframes, 10, "The local map holds the last N keyframe scans.");
DEFINE_double(keyframe_m, 1.0, "A scan becomes a keyframe after this translation (m) since the last one ...");
DEFINE_double(keyframe_deg, 10.0, "... or this rotation (degrees).");
DEFINE_double(min_range_m, 2.5, "Returns closer than this to the LiDAR are dropped (the vehicle itself).");
DEFINE_double(max_range_m, 100.0, "Returns farther than this are dropped.");
DEFINE_double(max_correspondence_m, 2.0, "gicp: the farthest point pair used (also the fitness score's range).");
DEFINE_int32(covariance_neighbours, 20, "gicp: neighbours of a point's surface covariance.");
DEFINE_double(ndt_resolution_m, 1.0, "ndt: cell size (m).");
DEFINE_int32(max_iterations, 40, "Registration iterations per scan, at most.");
DEFINE_bool(reject_moving, true,
            "Register each scan twice, the second time with only the voxels whose first return the last keyframe's "
            "scan confirms (traffic and other moving things left out); only those enter the map.");
DEFINE_double(static_tolerance_m, 0.1, "--reject_moving: a return is confirmed by one of the keyframe's within "
              "max(--static_tolerance_m, --static_tolerance_per_m * range) ...");
DEFINE_double(static_tolerance_per_m, 0.01, "... (per metre of range: the beams spread).");
DEFINE_int32(start_frame, 0, "First frame (0-based position among the dataset's frames).");
DEFINE_int32(max_frames, -1, "At most this many frames (default: all).");

namespace {

constexpr double kProgressPeriodS = 0.5;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

pdlvo::LidarOdometryOptions OptionsFromFlags() {
  pdlvo::LidarOdometryOptions o;
  o.method = pdlvo::ParseRegistrationMethod(FLAGS_method, "--method");
  o.voxel_m = FLAGS_voxel_m;
  o.map_voxel_m = FLAGS_map_voxel_m;
  o.map_keyframes = FLAGS_map_keyframes;
  o.keyframe_m = FLAGS_keyframe_m;
  o.keyframe_deg = FLAGS_keyframe_deg;
  o.min_range_m = FLAGS_min_range_m;
  o.max_range_m = FLAGS_max_range_m;
  o.max_correspondence_m = FLAGS_max_correspondence_m;
  o.covariance_neighbours = FLAGS_covariance_neighbours;
  o.ndt_resolution_m = FLAGS_ndt_resolution_m;
  o.max_iterations = FLAGS_max_iterations;
  o.reject_moving = FLAGS_reject_moving;
  o.static_tolerance_m = FLAGS_static_tolerance_m;
  o.static_tolerance_per_m = FLAGS_static_tolerance_per_m;
  try {
    pdlvo::CheckLidarOdometryOptions(o);
  } catch (const pdlvo::InputError& e) {
    throw pdlvo::InputError(std::string("--") + e.what());
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(
      &argc, &argv,
      "pdlvo_lidar_odometry --sequence=DIR [--format=...] --out=FILE.tum [--method=gicp|ndt] [--voxel_m=0.25]\n"
      "                     [--map_keyframes=10] [--keyframe_m=1] [--start_frame=N] [--max_frames=N] [--json=FILE]\n"
      "A LiDAR-only reference odometry: every scan (range-cropped, voxel-filtered) is registered to a local map of\n"
      "the last N keyframe scans in the world frame, from a constant-velocity guess. Writes T_w_body of every frame\n"
      "(body = the rig's body frame, w = the body of the first frame) as TUM, and prints the ATE when the sequence\n"
      "has ground truth. Exit status: 0 on success, 1 on any error (one line on stderr).",
      {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  return pdlvo::tools::RunTool("pdlvo_lidar_odometry", [] {
    if (FLAGS_sequence.empty() || FLAGS_out.empty()) throw pdlvo::InputError("--sequence and --out are required (see --help)");
    const pdlvo::LidarOdometryOptions options = OptionsFromFlags();
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(FLAGS_sequence);
    if (FLAGS_start_frame < 0 || FLAGS_start_frame >= dataset->num_frames())
      throw pdlvo::InputError("--start_frame must be within 0.." + std::to_string(dataset->num_frames() - 1));
    const int end = FLAGS_max_frames > 0 ? std::min(dataset->num_frames(), FLAGS_start_frame + FLAGS_max_frames)
                                         : dataset->num_frames();
    pdlvo::tools::ReportDataset(*dataset, "pdlvo_lidar_odometry");

    pdlvo::LidarOdometry odometry(dataset->rig().T_body_lidar, options);
    pdlvo::TumTrajectoryWriter writer(FLAGS_out);
    const std::unique_ptr<std::FILE, int (*)(std::FILE*)> frames_csv(
        FLAGS_frames_csv.empty() ? nullptr : std::fopen(FLAGS_frames_csv.c_str(), "w"), &std::fclose);
    if (!FLAGS_frames_csv.empty() && !frames_csv)
      throw pdlvo::FileError(FLAGS_frames_csv, "cannot open for writing");
    if (frames_csv)
      std::fprintf(frames_csv.get(), "frame,t,converged,keyframe,fitness_m2,scan_points,registered_points,map_points\n");
    pdlvo::Trajectory estimate;
    int keyframes = 0, predicted = 0;
    double fitness_sum = 0.0;
    const int total = end - FLAGS_start_frame;
    const auto start = std::chrono::steady_clock::now();
    auto last_progress = start;
    for (int i = FLAGS_start_frame; i < end; ++i) {
      // Only the scan is read; a missing or corrupt one costs its frame,
      // which takes the constant-velocity prediction.
      const pdlvo::Frame frame = dataset->ReadFrameTolerant(i);
      pdlvo::LidarFrameResult r;
      if (frame.scan.size() == 0) {
        std::fprintf(stderr, "\rpdlvo_lidar_odometry: frame %d: no scan; its pose is the constant-velocity prediction\n",
                     frame.index);
        r = odometry.Predict(frame.timestamp);
        ++predicted;
      } else {
        try {
          r = odometry.Process(frame.scan, frame.timestamp);
        } catch (const pdlvo::InputError& e) {
          throw pdlvo::InputError(dataset->dir() + ": frame " + std::to_string(frame.index) + ": " + e.what());
        }
      }
      if (frames_csv) {
        std::fprintf(frames_csv.get(), "%d,%.9f,%d,%d,%.6f,%d,%d,%d\n", frame.index, frame.timestamp, r.converged,
                     r.keyframe, r.fitness, r.scan_points, r.registered_points, r.map_points);
        std::fflush(frames_csv.get());
      }
      keyframes += r.keyframe;
      fitness_sum += r.fitness;
      estimate.push_back({frame.timestamp, r.T_w_b});
      writer.Append(estimate.back());
      const int done = static_cast<int>(estimate.size());
      if (done == total || Seconds(last_progress) >= kProgressPeriodS) {
        const double elapsed = Seconds(start);
        std::fprintf(stderr, "\rpdlvo_lidar_odometry: frame %d/%d, %d keyframes, %.1f frames/s, ETA %.0f s      ",
                     done, total, keyframes, done / elapsed, (total - done) * elapsed / done);
        std::fflush(stderr);
        last_progress = std::chrono::steady_clock::now();
      }
    }
    std::fprintf(stderr, "\n");
    const double ms_per_frame = 1000.0 * Seconds(start) / estimate.size();
    const double mean_fitness = estimate.size() > 1 ? fitness_sum / (estimate.size() - 1) : 0.0;
    std::printf("pdlvo_lidar_odometry: %zu frames (%d without a scan), %d keyframes, path %.2f m, %.1f ms per frame, "
                "mean fitness %.4f m^2\n",
                estimate.size(), predicted, keyframes, pdlvo::PathLength(estimate), ms_per_frame, mean_fitness);
    pdlvo::JsonObjectWriter json;
    json.AddInteger("frames", static_cast<int64_t>(estimate.size()));
    json.AddInteger("frames_without_scan", predicted);
    json.AddInteger("keyframes", keyframes);
    json.AddNumber("path_length_m", pdlvo::PathLength(estimate));
    json.AddNumber("frame_ms_mean", ms_per_frame);
    json.AddNumber("fitness_mean_m2", mean_fitness);
    if (const std::optional<pdlvo::Trajectory>& gt = dataset->ground_truth()) {
      if (const std::optional<pdlvo::AteEvaluation> ate = pdlvo::EvaluateAte(*gt, estimate)) {
        std::printf("ATE (SE(3) aligned): rmse %.4f m = %.3f%% of %.2f m\n", ate->ape.stats.rmse,
                    ate->ape.rmse_percent, ate->ape.path_length_m);
        json.AddNumber("gt_path_length_m", ate->ape.path_length_m);
        json.AddNumber("ate_rmse_m", ate->ape.stats.rmse);
        json.AddNumber("ate_percent", ate->ape.rmse_percent);
      }
    }
    if (!FLAGS_json.empty()) json.WriteFile(FLAGS_json);
    std::printf("wrote %s\n", FLAGS_out.c_str());
    return 0;
  });
}
