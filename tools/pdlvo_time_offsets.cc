// Checks each camera's capture-time offset (rig.yaml time_offset_s) against
// its images and estimates the offset that fits them.
#include <gflags/gflags.h>

#include <algorithm>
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
DEFINE_string(shifts_ms, "-40,-30,-20,-10,0,10,20,30,40",
              "Shifts of each camera's offset tried, in ms, increasing, at least three (0 is the rig as given).");
DEFINE_string(cameras, "all", "Cameras to check, one at a time: all, or a list such as 0,4.");
DEFINE_string(config, "", "Odometry config (YAML, as pdlvo_run --config): its tracking, selection, projection and "
                          "pyramid sections.");
DEFINE_string(json, "", "Write the curves and estimates as JSON to this file.");
DEFINE_int32(passes, 1,
             "Searches. After each, only the camera whose RMSE falls most (relative to its RMSE at shift 0, and "
             "on the same side of 0 in both halves of the pairs) is moved to its estimate, or to the end of the "
             "shifts where its lowest lies: a camera timed far off pulls the whole rig's track and with it the "
             "other cameras' curves, so a next search starts without the clearest error. The search settles when "
             "that camera would move by at most half a step.");
DEFINE_string(out_rig, "",
              "Write the rig with the offsets the passes mended (mask paths absolute). Compare the odometry with "
              "both rigs before keeping one: an estimate whose two halves of the pairs disagree is weak.");

namespace {

std::string Milliseconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%+.1f", 1e3 * seconds);
  return text;
}

// Prints one camera's row (its offset, the RMSE per shift, the estimates)
// and returns it as JSON.
pdlvo::JsonObjectWriter Report(const pdlvo::RigCamera& camera, const pdlvo::OffsetCurve& curve) {
  std::printf("%-24s %9s", (std::to_string(curve.camera) + " " + camera.name).c_str(),
              Milliseconds(camera.time_offset_s).c_str());
  for (double r : curve.rmse) std::printf(" %7.3f", r);
  const auto text_of = [](const std::optional<double>& shift) {
    return shift ? Milliseconds(*shift) : std::string("-");
  };
  std::printf("   %s (%s, %s) -> %s\n", text_of(curve.best_shift_s).c_str(), text_of(curve.first_half_shift_s).c_str(),
              text_of(curve.second_half_shift_s).c_str(),
              curve.best_shift_s ? Milliseconds(camera.time_offset_s + *curve.best_shift_s).c_str()
                                 : "no estimate: the lowest at an end of the shifts (widen them) or beside one without "
                                   "an RMSE");
  pdlvo::JsonObjectWriter json;
  json.AddInteger("camera", curve.camera);
  json.AddString("name", camera.name);
  json.AddNumber("time_offset_s", camera.time_offset_s);
  const auto numbers = [](const auto& values) {
    std::string text = "[";
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double value = values[i];
      text += (i == 0 ? "" : ", ") + (std::isfinite(value) ? pdlvo::ExactNumberText(value) : std::string("null"));
    }
    return text + "]";
  };
  const auto nested = [&numbers](const auto& rows) {
    std::string text = "[";
    for (std::size_t i = 0; i < rows.size(); ++i) text += (i == 0 ? "" : ", ") + numbers(rows[i]);
    return text + "]";
  };
  json.AddRaw("rmse", numbers(curve.rmse));
  json.AddRaw("first_half_rmse", numbers(curve.first_half_rmse));
  json.AddRaw("second_half_rmse", numbers(curve.second_half_rmse));
  json.AddRaw("pair_rmse", nested(curve.pair_rmse));  // [shift][pair], null where the pair did not track
  json.AddRaw("pair_blocks", nested(curve.pair_blocks));
  const auto add_shift = [&json](const std::string& key, const std::optional<double>& shift) {
    if (shift) {
      json.AddNumber(key, *shift);
    } else {
      json.AddRaw(key, "null");
    }
  };
  add_shift("best_shift_s", curve.best_shift_s);
  add_shift("first_half_shift_s", curve.first_half_shift_s);
  add_shift("second_half_shift_s", curve.second_half_shift_s);
  if (curve.best_shift_s) json.AddNumber("estimated_time_offset_s", camera.time_offset_s + *curve.best_shift_s);
  return json;
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(
      &argc, &argv,
      "pdlvo_time_offsets --sequence=DIR [--format=...] [--reference=FILE.tum] [--first=0 --last=-1 --step=1\n"
      "                   --gap=2] [--shifts_ms=-40,-30,...,40] [--cameras=all|0,4,...] [--config=FILE]\n"
      "                   [--passes=1] [--json=FILE] [--out_rig=rig.yaml]\n"
      "For each camera and each shift of its time_offset_s, tracks the frame pairs (k, k + gap) with the whole\n"
      "rig from the reference motion and pools the RMSE of that camera's own blocks (keyframe and current image\n"
      "from it); a camera timed wrongly is placed where the rig was at another time, and its residuals grow.\n"
      "Prints each camera's RMSE per shift and the offset where a parabola through the lowest RMSE and its\n"
      "two neighbours has its minimum; mends the camera whose RMSE falls most (--passes: search again after it).",
      {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  pdlvo::tools::ReuseFreedMemory();  // every track allocates and frees the same megabytes
  return pdlvo::tools::RunTool("pdlvo_time_offsets", [] {
    if (FLAGS_sequence.empty()) throw pdlvo::InputError("--sequence is required (see --help)");
    if (FLAGS_step < 1 || FLAGS_gap < 1) throw pdlvo::InputError("--step and --gap must be at least 1");
    if (FLAGS_passes < 1) throw pdlvo::InputError("--passes must be at least 1");
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(FLAGS_sequence);
    pdlvo::tools::ReportDataset(*dataset, "pdlvo_time_offsets");
    const pdlvo::Rig& rig = dataset->rig();

    pdlvo::TimeOffsetSearchOptions options;
    if (!FLAGS_config.empty()) options.odometry = pdlvo::ReadOdometryConfig(FLAGS_config);
    options.shifts_s.clear();
    for (double ms : pdlvo::tools::ParseDoubleList(FLAGS_shifts_ms, "shifts_ms")) options.shifts_s.push_back(ms / 1e3);
    if (std::find(options.shifts_s.begin(), options.shifts_s.end(), 0.0) == options.shifts_s.end())
      throw pdlvo::InputError("--shifts_ms must include 0 (the rig as given)");
    if (FLAGS_cameras != "all") options.cameras = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
    for (std::size_t i = 0; i < options.cameras.size(); ++i) {
      const int c = options.cameras[i];
      if (c < 0 || c >= rig.num_cameras())
        throw pdlvo::InputError("--cameras: " + std::to_string(c) + " is not a camera of the rig (0.." +
                                std::to_string(rig.num_cameras() - 1) + ")");
      if (std::find(options.cameras.begin(), options.cameras.begin() + i, c) != options.cameras.begin() + i)
        throw pdlvo::InputError("--cameras: " + std::to_string(c) + " is given twice");
    }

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

    double smallest_step = INFINITY;
    for (std::size_t s = 1; s < options.shifts_s.size(); ++s)
      smallest_step = std::min(smallest_step, options.shifts_s[s] - options.shifts_s[s - 1]);
    pdlvo::Rig current = rig;
    std::vector<pdlvo::JsonObjectWriter> json_passes;
    bool settled = false;
    for (int pass = 1; pass <= FLAGS_passes && !settled; ++pass) {
      const std::vector<pdlvo::OffsetCurve> curves =
          pdlvo::SearchTimeOffsets(*dataset, current, pairs, options, [pass](int done, int total) {
            std::fprintf(stderr, "\rpass %d: pair %d / %d", pass, done, total);
            if (done == total) std::fprintf(stderr, "\n");
          });
      std::printf("pass %d, same-camera RMSE per shift of the camera's offset (ms):\n%-24s %9s", pass, "camera",
                  "offset");
      for (double s : options.shifts_s) std::printf(" %7s", Milliseconds(s).c_str());
      std::printf("   best shift (first, second half of the pairs) -> offset\n");
      pdlvo::JsonObjectWriter json_pass;
      std::vector<pdlvo::JsonObjectWriter> json_cameras;
      for (const pdlvo::OffsetCurve& curve : curves) json_cameras.push_back(Report(current.cameras[curve.camera], curve));
      json_pass.AddObjectArray("cameras", json_cameras);
      const std::optional<pdlvo::CameraToMend> mend = pdlvo::MostImproved(curves);
      settled = !mend || std::abs(mend->shift_s) <= 0.5 * smallest_step;
      if (mend) {
        const int c = curves[mend->curve].camera;
        std::printf("pass %d: camera %d's RMSE falls most, by %.1f%% at a shift of %s ms", pass, c, 100.0 * mend->fall,
                    Milliseconds(mend->shift_s).c_str());
        json_pass.AddInteger("camera_to_mend", c);
        json_pass.AddNumber("shift_s", mend->shift_s);
        json_pass.AddNumber("fall", mend->fall);
        if (!settled) {
          current.cameras[c].time_offset_s += mend->shift_s;
          std::printf(": its offset is now %s ms\n", Milliseconds(current.cameras[c].time_offset_s).c_str());
        } else {
          std::printf(", within half a step: settled\n");
        }
      } else {
        std::printf("pass %d: no camera's RMSE falls below its RMSE at shift 0 in both halves of the pairs: "
                    "settled\n", pass);
      }
      json_passes.push_back(json_pass);
    }
    if (!settled)
      std::printf("after %d pass(es) a camera was mended: search again from the rig --out_rig writes, or with more "
                  "--passes, to see whether another stands out\n",
                  FLAGS_passes);
    std::printf("%-24s %9s %9s\n", "camera", "given", "estimated");
    for (int c = 0; c < rig.num_cameras(); ++c)
      std::printf("%-24s %9s %9s\n", (std::to_string(c) + " " + rig.cameras[c].name).c_str(),
                  Milliseconds(rig.cameras[c].time_offset_s).c_str(),
                  Milliseconds(current.cameras[c].time_offset_s).c_str());
    if (!FLAGS_json.empty()) {
      pdlvo::JsonObjectWriter json;
      json.AddInteger("pairs", static_cast<int64_t>(pairs.size()));
      std::string shifts = "[", offsets = "[";
      for (std::size_t s = 0; s < options.shifts_s.size(); ++s)
        shifts += (s == 0 ? "" : ", ") + pdlvo::ExactNumberText(options.shifts_s[s]);
      for (int c = 0; c < current.num_cameras(); ++c)
        offsets += (c == 0 ? "" : ", ") + pdlvo::ExactNumberText(current.cameras[c].time_offset_s);
      json.AddRaw("shifts_s", shifts + "]");
      json.AddObjectArray("passes", json_passes);
      json.AddBool("settled", settled);
      json.AddRaw("estimated_time_offsets_s", offsets + "]");
      json.WriteFile(FLAGS_json);
    }
    if (!FLAGS_out_rig.empty()) {
      for (pdlvo::RigCamera& camera : current.cameras)
        if (!camera.mask_file.empty() && std::filesystem::path(camera.mask_file).is_relative())
          camera.mask_file = std::filesystem::absolute(std::filesystem::path(dataset->dir()) / camera.mask_file);
      pdlvo::WriteRigYaml(current, FLAGS_out_rig);
      std::printf("wrote %s\n", FLAGS_out_rig.c_str());
    }
    return 0;
  });
}
