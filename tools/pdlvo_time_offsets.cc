// Checks each camera's capture-time offset (rig.yaml time_offset_s) against
// its images and estimates the offset that fits them.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/errors.h"
#include "common/json_writer.h"
#include "common/yaml_util.h"
#include "dataset_flags.h"
#include "io/trajectory_io.h"
#include "odometry/odometry_config.h"
#include "odometry/time_offset_search.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Required.");
DEFINE_string(reference, "",
              "The motion to track from: a TUM trajectory with a pose per frame (e.g. pdlvo_run's trajectory.tum, "
              "which makes the check free of ground truth), matched to the frames by timestamp within 1 ms. "
              "Default: the dataset's ground truth.");
DEFINE_int32(first, 0, "First keyframe position of the frame pairs.");
DEFINE_int32(last, -1, "Last keyframe position (-1: as far as the sequence goes).");
DEFINE_int32(step, 1, "Keyframe positions step by this.");
DEFINE_int32(gap, 2, "Each pair tracks the frame this many positions after its keyframe.");
DEFINE_string(shifts_ms, "-30,-20,-10,0,10,20,30",
              "Shifts of each camera's offset tried, in ms, increasing, at least three (0 is the rig as given).");
DEFINE_string(cameras, "all", "Cameras to check, one at a time: all, or a list such as 0,4.");
DEFINE_string(config, "", "Odometry config (YAML, as pdlvo_run --config): its tracking, selection, projection and "
                          "pyramid sections.");
DEFINE_string(json, "", "Write the curves and estimates as JSON to this file.");
DEFINE_string(out_rig, "",
              "Write the rig with the estimated offsets: a camera's estimate replaces its offset where the given one "
              "lies more than twice the estimate's spread (its standard deviation over resamplings of the pairs) "
              "away; the others, and those whose lowest RMSE is at an end of the shifts, keep theirs. Mask paths "
              "are written absolute.");

namespace {

std::string Milliseconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%+.1f", 1e3 * seconds);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(
      &argc, &argv,
      "pdlvo_time_offsets --sequence=DIR [--format=...] [--reference=FILE.tum] [--first=0 --last=-1 --step=1\n"
      "                   --gap=2] [--shifts_ms=-30,-20,...,30] [--cameras=all|0,4,...] [--config=FILE]\n"
      "                   [--json=FILE] [--out_rig=rig.yaml]\n"
      "For each camera and each shift of its time_offset_s, tracks the frame pairs (k, k + gap) with the whole\n"
      "rig from the reference motion and pools the RMSE of that camera's own blocks (keyframe and current image\n"
      "from it); a camera timed wrongly is placed where the rig was at another time, and its residuals grow.\n"
      "Prints each camera's RMSE per shift and the offset where a parabola through the lowest three has its\n"
      "minimum.",
      {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  return pdlvo::tools::RunTool("pdlvo_time_offsets", [] {
    if (FLAGS_sequence.empty()) throw pdlvo::InputError("--sequence is required (see --help)");
    if (FLAGS_step < 1 || FLAGS_gap < 1) throw pdlvo::InputError("--step and --gap must be at least 1");
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(FLAGS_sequence);
    pdlvo::tools::ReportDataset(*dataset, "pdlvo_time_offsets");
    const pdlvo::Rig& rig = dataset->rig();

    pdlvo::TimeOffsetSearchOptions options;
    if (!FLAGS_config.empty()) options.odometry = pdlvo::ReadOdometryConfig(FLAGS_config);
    options.shifts_s.clear();
    for (double ms : pdlvo::tools::ParseDoubleList(FLAGS_shifts_ms, "shifts_ms")) options.shifts_s.push_back(ms / 1e3);
    if (FLAGS_cameras != "all") options.cameras = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
    for (int c : options.cameras)
      if (c < 0 || c >= rig.num_cameras())
        throw pdlvo::InputError("--cameras: " + std::to_string(c) + " is not a camera of the rig (0.." +
                                std::to_string(rig.num_cameras() - 1) + ")");

    pdlvo::Trajectory reference;
    if (!FLAGS_reference.empty()) {
      reference = pdlvo::ReadTumTrajectory(FLAGS_reference);
    } else if (dataset->ground_truth()) {
      reference = *dataset->ground_truth();
    } else {
      throw pdlvo::InputError(FLAGS_sequence + ": no ground truth; give the motion with --reference");
    }
    const int last = FLAGS_last < 0 ? dataset->num_frames() - 1 : FLAGS_last;
    const std::vector<pdlvo::ReferencePair> pairs = pdlvo::ReferencePairs(
        pdlvo::PosesAtFrames(reference, dataset->stamps(), 1e-3), FLAGS_first, last, FLAGS_step, FLAGS_gap);
    if (pairs.empty())
      throw pdlvo::InputError("no frame pair of positions " + std::to_string(FLAGS_first) + ".." +
                              std::to_string(last) + " (gap " + std::to_string(FLAGS_gap) +
                              ") has reference poses for both frames and their neighbours");
    std::fprintf(stderr, "pdlvo_time_offsets: %zu frame pairs, %zu shifts\n", pairs.size(), options.shifts_s.size());

    const std::vector<pdlvo::OffsetCurve> curves =
        pdlvo::SearchTimeOffsets(*dataset, pairs, options, [](int done, int total) {
          std::fprintf(stderr, "\rpair %d / %d", done, total);
          if (done == total) std::fprintf(stderr, "\n");
        });

    std::printf("same-camera RMSE per shift of the camera's offset (ms):\n%-24s %9s", "camera", "offset");
    for (double s : options.shifts_s) std::printf(" %7s", Milliseconds(s).c_str());
    std::printf("   best shift +- spread -> offset\n");
    pdlvo::Rig corrected = rig;
    std::vector<pdlvo::JsonObjectWriter> json_cameras;
    for (const pdlvo::OffsetCurve& curve : curves) {
      const pdlvo::RigCamera& camera = rig.cameras[curve.camera];
      std::printf("%-24s %9s", (std::to_string(curve.camera) + " " + camera.name).c_str(),
                  Milliseconds(camera.time_offset_s).c_str());
      for (double r : curve.rmse) std::printf(" %7.3f", r);
      pdlvo::JsonObjectWriter json;
      json.AddInteger("camera", curve.camera);
      json.AddString("name", camera.name);
      json.AddNumber("time_offset_s", camera.time_offset_s);
      std::string rmse = "[", blocks = "[", tracked = "[";
      for (std::size_t s = 0; s < curve.rmse.size(); ++s) {
        const std::string comma = s == 0 ? "" : ", ";
        rmse += comma + (std::isfinite(curve.rmse[s]) ? pdlvo::ExactNumberText(curve.rmse[s]) : "null");
        blocks += comma + std::to_string(curve.blocks[s]);
        tracked += comma + std::to_string(curve.pairs_tracked[s]);
      }
      json.AddRaw("rmse", rmse + "]");
      // Per shift, per pair: the camera's RMSE (null: not tracked) and blocks.
      std::string pair_rmse = "[", pair_blocks = "[";
      for (std::size_t s = 0; s < curve.pair_rmse.size(); ++s) {
        pair_rmse += s == 0 ? "[" : ", [";
        pair_blocks += s == 0 ? "[" : ", [";
        for (std::size_t p = 0; p < curve.pair_rmse[s].size(); ++p) {
          const std::string comma = p == 0 ? "" : ", ";
          const double value = curve.pair_rmse[s][p];
          pair_rmse += comma + (std::isfinite(value) ? pdlvo::ExactNumberText(value) : "null");
          pair_blocks += comma + std::to_string(curve.pair_blocks[s][p]);
        }
        pair_rmse += "]";
        pair_blocks += "]";
      }
      json.AddRaw("pair_rmse", pair_rmse + "]");
      json.AddRaw("pair_blocks", pair_blocks + "]");
      json.AddRaw("blocks", blocks + "]");
      json.AddRaw("pairs_tracked", tracked + "]");
      if (curve.best_shift_s) {
        const double shift = *curve.best_shift_s, spread = curve.best_shift_stddev_s.value_or(INFINITY);
        const double offset = camera.time_offset_s + shift;
        // The estimate replaces the given offset only where the given one lies
        // outside its spread over the pairs.
        const bool clear = std::abs(shift) > 2.0 * spread;
        if (clear) corrected.cameras[curve.camera].time_offset_s = offset;
        std::printf("   %s +- %.1f -> %s%s\n", Milliseconds(shift).c_str(), 1e3 * spread, Milliseconds(offset).c_str(),
                    clear ? "" : " (within twice its spread: kept)");
        json.AddNumber("best_shift_s", shift);
        json.AddNumber("best_shift_stddev_s", spread);
        json.AddNumber("estimated_time_offset_s", offset);
        json.AddBool("changed", clear);
      } else {
        std::printf("   lowest at an end of the shifts: widen them\n");
        json.AddRaw("best_shift_s", "null");
        json.AddBool("changed", false);
      }
      json_cameras.push_back(json);
    }
    if (!FLAGS_json.empty()) {
      pdlvo::JsonObjectWriter json;
      json.AddInteger("pairs", static_cast<int64_t>(pairs.size()));
      std::string shifts = "[";
      for (std::size_t s = 0; s < options.shifts_s.size(); ++s)
        shifts += (s == 0 ? "" : ", ") + pdlvo::ExactNumberText(options.shifts_s[s]);
      json.AddRaw("shifts_s", shifts + "]");
      json.AddObjectArray("cameras", json_cameras);
      json.WriteFile(FLAGS_json);
    }
    if (!FLAGS_out_rig.empty()) {
      for (pdlvo::RigCamera& camera : corrected.cameras)
        if (!camera.mask_file.empty() && std::filesystem::path(camera.mask_file).is_relative())
          camera.mask_file = std::filesystem::absolute(std::filesystem::path(dataset->dir()) / camera.mask_file);
      pdlvo::WriteRigYaml(corrected, FLAGS_out_rig);
      std::printf("wrote %s\n", FLAGS_out_rig.c_str());
    }
    return 0;
  });
}
