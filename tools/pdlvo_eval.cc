// pdlvo_eval: absolute (APE) or relative (RPE) trajectory error of an
// estimate against ground truth, with the conventions of the evo tool.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "common/errors.h"
#include "common/json_writer.h"
#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "io/trajectory_io.h"
#include "tool_common.h"

DEFINE_string(gt, "", "Ground-truth (reference) trajectory file. Required.");
DEFINE_string(est, "", "Estimated trajectory file. Required.");
DEFINE_string(format, "tum",
              "Format of both files: 'tum' (t tx ty tz qx qy qz qw; poses are associated "
              "by nearest timestamp) or 'kitti' (3x4 matrices; poses pair by line index).");
DEFINE_string(metric, "ape",
              "'ape': absolute translation error after alignment; 'rpe': translation "
              "part of the relative pose error over --delta.");
DEFINE_string(align, "se3",
              "Umeyama alignment of the estimate onto the ground truth: 'se3', 'sim3' "
              "(also scale) or 'none'. For RPE, se3 changes nothing (the RPE is "
              "invariant to a rigid motion); sim3 rescales the estimate.");
DEFINE_double(delta, 1.0, "RPE only: distance between the two poses of a pair, in --delta_unit.");
DEFINE_string(delta_unit, "frames",
              "RPE only: unit of --delta, 'frames' or 'm' (path length along the estimate).");
DEFINE_double(t_max_diff, 0.01,
              "TUM only: largest time difference (s) for two poses to be associated.");
DEFINE_string(json, "", "If set, also write the results as a JSON object to this file.");

namespace pdlvo {
namespace {

constexpr char kUsage[] =
    "Trajectory error of an estimate against ground truth, computed as the evo tool\n"
    "(evo_ape / evo_rpe, translation part) does.\n"
    "\n"
    "  pdlvo_eval --gt=FILE --est=FILE [--format=tum|kitti] [--metric=ape|rpe]\n"
    "             [--align=se3|sim3|none] [--delta=1 --delta_unit=frames|m]\n"
    "             [--t_max_diff=0.01] [--json=FILE]\n"
    "\n"
    "APE: each estimated pose is paired with a ground-truth pose (TUM: the nearest\n"
    "timestamp within --t_max_diff; KITTI: the same line), the estimate is aligned\n"
    "(Umeyama), and rmse, mean, median, std, min, max of the position errors are\n"
    "printed in metres, with the rmse as a percentage of the ground-truth path length.\n"
    "RPE: the same pairing, then the translation error of the relative motion\n"
    "between poses --delta apart (consecutive pairs).\n"
    "Exit status: 0 on success, 1 on any error (one line on stderr).\n"
    "--helpfull also lists the flags of the linked libraries.";

template <typename Enum>
struct Choice {
  const char* name;
  Enum value;
};

template <typename Enum, size_t N>
Enum ParseChoice(const char* flag, const std::string& value, const Choice<Enum> (&choices)[N]) {
  std::string names;
  for (const Choice<Enum>& choice : choices) {
    if (value == choice.name) return choice.value;
    names += names.empty() ? std::string("'") + choice.name + "'"
                           : std::string(", '") + choice.name + "'";
  }
  throw InputError(std::string("--") + flag + " must be one of " + names + ", got '" + value +
                   "'");
}

enum class Format { kTum, kKitti };
enum class Metric { kApe, kRpe };

const char* AlignmentTitle(Alignment alignment) {
  switch (alignment) {
    case Alignment::kSE3: return "(with SE(3) Umeyama alignment)";
    case Alignment::kSim3: return "(with Sim(3) Umeyama alignment)";
    case Alignment::kNone: break;
  }
  return "(not aligned)";
}

// Pairs the poses of the two files: by time (TUM) or by line (KITTI).
TrajectoryPair LoadPairs(Format format) {
  if (format == Format::kKitti) {
    TrajectoryPair pair{ReadKittiTrajectory(FLAGS_gt), ReadKittiTrajectory(FLAGS_est)};
    if (pair.ref.size() != pair.est.size()) {
      throw InputError("KITTI files pair by line index and must have as many poses: " +
                       FLAGS_gt + " has " + std::to_string(pair.ref.size()) + ", " +
                       FLAGS_est + " has " + std::to_string(pair.est.size()));
    }
    return pair;
  }
  const Trajectory ref = ReadTumTrajectory(FLAGS_gt);
  const Trajectory est = ReadTumTrajectory(FLAGS_est);
  const std::vector<IndexPair> pairs = AssociateByTime(ref, est, FLAGS_t_max_diff);
  if (pairs.empty()) {
    throw InputError("no pose of " + FLAGS_est + " is within --t_max_diff=" +
                     std::to_string(FLAGS_t_max_diff) + " s of a pose of " + FLAGS_gt);
  }
  std::printf("associated %zu of max. %zu possible pose pairs by time (max. diff %g s)\n\n",
              pairs.size(), std::min(ref.size(), est.size()), FLAGS_t_max_diff);
  return SelectPairs(ref, est, pairs);
}

void PrintStatistics(const ErrorStatistics& s) {
  const std::pair<const char*, double> rows[] = {
      {"max", s.max},   {"mean", s.mean}, {"median", s.median}, {"min", s.min},
      {"rmse", s.rmse}, {"sse", s.sse},   {"std", s.std}};
  for (const auto& [name, value] : rows) std::printf("%10s\t%.6f\n", name, value);
  std::printf("%10s\t%zu\n", "pairs", s.count);
}

void AddStatistics(const ErrorStatistics& s, JsonObjectWriter* json) {
  json->AddInteger("pairs", static_cast<int64_t>(s.count));
  json->AddNumber("rmse", s.rmse);
  json->AddNumber("mean", s.mean);
  json->AddNumber("median", s.median);
  json->AddNumber("std", s.std);
  json->AddNumber("min", s.min);
  json->AddNumber("max", s.max);
  json->AddNumber("sse", s.sse);
}

struct Options {
  Format format;
  Metric metric;
  Alignment alignment;
  DeltaUnit delta_unit;
};

Options ParseOptions() {
  if (FLAGS_gt.empty() || FLAGS_est.empty()) {
    throw InputError("--gt and --est are required (see --help)");
  }
  Options options;
  options.format = ParseChoice("format", FLAGS_format,
                               {Choice<Format>{"tum", Format::kTum}, {"kitti", Format::kKitti}});
  options.metric = ParseChoice("metric", FLAGS_metric,
                               {Choice<Metric>{"ape", Metric::kApe}, {"rpe", Metric::kRpe}});
  options.alignment = ParseChoice("align", FLAGS_align,
                                  {Choice<Alignment>{"se3", Alignment::kSE3},
                                   {"sim3", Alignment::kSim3},
                                   {"none", Alignment::kNone}});
  options.delta_unit = ParseChoice(
      "delta_unit", FLAGS_delta_unit,
      {Choice<DeltaUnit>{"frames", DeltaUnit::kFrames}, {"m", DeltaUnit::kMeters}});
  if (options.delta_unit == DeltaUnit::kFrames &&
      (!(FLAGS_delta >= 1.0) || FLAGS_delta != std::floor(FLAGS_delta))) {
    throw InputError("--delta must be an integer >= 1 with --delta_unit=frames, got " +
                     std::to_string(FLAGS_delta));
  }
  if (options.delta_unit == DeltaUnit::kMeters && !(FLAGS_delta > 0.0)) {
    throw InputError("--delta must be > 0 with --delta_unit=m, got " +
                     std::to_string(FLAGS_delta));
  }
  if (!(FLAGS_t_max_diff >= 0.0)) throw InputError("--t_max_diff must be >= 0");
  return options;
}

void Run() {
  const Options options = ParseOptions();
  const TrajectoryPair pair = LoadPairs(options.format);
  JsonObjectWriter json;
  json.AddString("metric", FLAGS_metric);
  json.AddString("align", FLAGS_align);
  json.AddString("format", FLAGS_format);
  json.AddString("gt", FLAGS_gt);
  json.AddString("est", FLAGS_est);
  if (options.metric == Metric::kApe) {
    const ApeResult ape = ComputeApe(pair.ref, pair.est, options.alignment);
    std::printf("APE w.r.t. translation part (m)\n%s\n\n", AlignmentTitle(options.alignment));
    PrintStatistics(ape.stats);
    std::printf("%10s\t%.6f\n%10s\t%.6f\n", "path (m)", ape.path_length_m, "rmse (%)",
                ape.rmse_percent);
    AddStatistics(ape.stats, &json);
    json.AddNumber("path_length_m", ape.path_length_m);
    json.AddNumber("rmse_percent", ape.rmse_percent);
  } else {
    const RpeResult rpe =
        ComputeRpe(pair.ref, pair.est, {FLAGS_delta, options.delta_unit, options.alignment});
    std::printf("RPE w.r.t. translation part (m)\nfor delta = %g (%s) using consecutive pairs\n"
                "%s\n\n",
                FLAGS_delta, FLAGS_delta_unit.c_str(), AlignmentTitle(options.alignment));
    PrintStatistics(rpe.stats);
    AddStatistics(rpe.stats, &json);
    json.AddNumber("delta", FLAGS_delta);
    json.AddString("delta_unit", FLAGS_delta_unit);
  }
  if (!FLAGS_json.empty()) json.WriteFile(FLAGS_json);
}

}  // namespace
}  // namespace pdlvo

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(&argc, &argv, pdlvo::kUsage, __FILE__);
  return pdlvo::tools::RunTool("pdlvo_eval", [] {
    pdlvo::Run();
    return 0;
  });
}
