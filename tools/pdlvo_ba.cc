// Window bundle adjustment of a few keyframes of a sequence, from perturbed
// ground truth, with optional marginalisation.
#include <gflags/gflags.h>

#include <cstdio>
#include <random>
#include <vector>

#include "common/errors.h"
#include "common/json_writer.h"
#include "dataset_flags.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "odometry/odometry_config.h"
#include "problems/window_ba.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder with ground truth (see --format). Required.");
DEFINE_string(keyframes, "", "Comma-separated frame numbers to use as keyframes, e.g. 0,2,4,6,8,10. Required.");
DEFINE_double(noise_rot_deg, 1.0, "Random rotation added to every keyframe but the first (degrees).");
DEFINE_double(noise_trans_m, 0.1, "Random translation added to every keyframe but the first (m).");
DEFINE_int32(seed, 1, "Seed of the noise.");
DEFINE_double(stretch, 1.0,
              "Scale every keyframe's position relative to the first by this before the noise (1: none): does the "
              "BA see the length of the path?");
DEFINE_int32(marginalize, 0, "Marginalise this many keyframes (the oldest each time), re-solving after each.");
DEFINE_int32(points, 1000,
             "Points per keyframe (whole rig). With --config the default is the config's ba_points_per_keyframe.");
DEFINE_string(config, "",
              "Odometry config (YAML, as pdlvo_run --config; {} gives the odometry's defaults): the BA takes its ba, "
              "pyramid, selection and projection sections and its points per keyframe as the odometry does. "
              "Without it, the window BA's own defaults (three pyramid levels) and --points.");
DEFINE_string(json, "", "Write the result as JSON to this file.");

namespace {

struct Error {
  double trans_m = 0.0, rot_deg = 0.0;
};

// RMSE over keyframes of the error of the pose relative to the first keyframe.
Error RelativeError(const pdlvo::WindowBA& ba, const pdlvo::Trajectory& gt) {
  const auto& kfs = ba.keyframes();
  const Eigen::Isometry3d first = pdlvo::PoseFromArray(kfs.front().T_w_b.data());
  double st = 0.0, sr = 0.0;
  for (const auto& k : kfs) {
    const Eigen::Isometry3d est = first.inverse() * pdlvo::PoseFromArray(k.T_w_b.data());
    const Eigen::Isometry3d truth = gt[kfs.front().id].T_w_b.inverse() * gt[k.id].T_w_b;
    const Eigen::Isometry3d d = truth.inverse() * est;
    st += d.translation().squaredNorm();
    sr += std::pow(pdlvo::SO3Log(Eigen::Matrix3d(d.linear())).norm() * 180.0 / M_PI, 2);
  }
  return {std::sqrt(st / kfs.size()), std::sqrt(sr / kfs.size())};
}

// Per keyframe after the first: its pose relative to the first against the
// truth's, and the ratio of the two translations' lengths (below 1: the
// window came out too short).
struct KeyframeError {
  int id = 0;
  double trans_m = 0.0, rot_deg = 0.0, length_ratio = 1.0;
};

std::vector<KeyframeError> KeyframeErrors(const pdlvo::WindowBA& ba, const pdlvo::Trajectory& gt) {
  const auto& kfs = ba.keyframes();
  const Eigen::Isometry3d first = pdlvo::PoseFromArray(kfs.front().T_w_b.data());
  std::vector<KeyframeError> errors;
  for (std::size_t i = 1; i < kfs.size(); ++i) {
    const Eigen::Isometry3d est = first.inverse() * pdlvo::PoseFromArray(kfs[i].T_w_b.data());
    const Eigen::Isometry3d truth = gt[kfs.front().id].T_w_b.inverse() * gt[kfs[i].id].T_w_b;
    const Eigen::Isometry3d d = truth.inverse() * est;
    errors.push_back({kfs[i].id, d.translation().norm(),
                      pdlvo::SO3Log(Eigen::Matrix3d(d.linear())).norm() * 180.0 / M_PI,
                      est.translation().norm() / truth.translation().norm()});
  }
  return errors;
}

pdlvo::JsonObjectWriter ErrorJson(const Error& e) {
  pdlvo::JsonObjectWriter json;
  json.AddNumber("trans_err_m", e.trans_m);
  json.AddNumber("rot_err_deg", e.rot_deg);
  return json;
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(
      &argc, &argv,
      "pdlvo_ba --sequence=DIR [--format=auto|pdlvo|kitti|nclt] --keyframes=I1,I2,...\n"
      "         [--noise_rot_deg=X --noise_trans_m=Y --seed=S] [--stretch=S] [--marginalize=K]\n"
      "         [--config=FILE] [--json=FILE]\n"
      "Takes the listed frames as keyframes (LiDAR depth for each), starts from ground truth\n"
      "perturbed by the noise (the first keyframe exact: it holds the gauge), runs the window\n"
      "bundle adjustment, optionally marginalises keyframes, and reports the errors relative to\n"
      "ground truth before and after (RMSE over keyframes of the pose relative to the first), then\n"
      "per keyframe its error and the ratio of its distance from the first to the truth's.",
      {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  return pdlvo::tools::RunTool("pdlvo_ba", [] {
    if (FLAGS_sequence.empty() || FLAGS_keyframes.empty())
      throw pdlvo::InputError("--sequence and --keyframes are required (see --help)");
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(FLAGS_sequence);
    pdlvo::tools::ReportDataset(*dataset, "pdlvo_ba");
    const pdlvo::Dataset& reader = *dataset;
    if (!reader.ground_truth()) throw pdlvo::InputError(FLAGS_sequence + ": needs ground truth");
    const std::vector<int> frames = pdlvo::tools::ParseIntList(FLAGS_keyframes, "keyframes");
    if (frames.size() < 2) throw pdlvo::InputError("--keyframes: at least two are needed");
    if (FLAGS_marginalize < 0 || FLAGS_marginalize > static_cast<int>(frames.size()) - 2)
      throw pdlvo::InputError("--marginalize must leave at least two keyframes");
    const auto& gt = *reader.ground_truth();
    const bool with_config = !FLAGS_config.empty();
    const pdlvo::OdometryOptions options =
        with_config ? pdlvo::ReadOdometryConfig(FLAGS_config) : pdlvo::OdometryOptions();
    const bool points_given = !gflags::GetCommandLineFlagInfoOrDie("points").is_default;
    if (FLAGS_points < 1) throw pdlvo::InputError("--points must be positive");
    if (!(FLAGS_stretch > 0.0)) throw pdlvo::InputError("--stretch must be positive");
    pdlvo::WindowBA ba(reader.rig(), with_config ? options.ba : pdlvo::WindowBAOptions());
    std::mt19937 rng(FLAGS_seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d first_position = Eigen::Vector3d::Zero();  // the first keyframe's: --stretch keeps it
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const int f = frames[i];
      if (f < 0 || f >= reader.num_frames() || f >= static_cast<int>(gt.size()))
        throw pdlvo::InputError("--keyframes: frame " + std::to_string(f) + " is not in the sequence");
      if (i == 0) first_position = gt[f].T_w_b.translation();
      const pdlvo::Frame frame = reader.ReadFrame(f);
      pdlvo::WindowKeyframe k;
      k.id = f;
      Eigen::Isometry3d T = gt[f].T_w_b;
      T.translation() = first_position + FLAGS_stretch * (T.translation() - first_position);
      if (i > 0) {
        const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
        const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
        T = T * pdlvo::MakeIsometry(pdlvo::SO3ExpQuaternion(FLAGS_noise_rot_deg * M_PI / 180.0 * axis),
                                    FLAGS_noise_trans_m * dir);
      }
      k.T_w_b = pdlvo::PoseToVector(T);
      k.pyramids = pdlvo::BuildPyramids(frame.images, with_config ? options.pyramid : pdlvo::PyramidOptions());
      pdlvo::SelectionOptions selection = with_config ? options.selection : pdlvo::SelectionOptions();
      if (!with_config) selection.target_total = FLAGS_points;
      const std::vector<pdlvo::DepthPoint> selected = pdlvo::SelectPoints(
          frame.images, reader.rig(),
          pdlvo::ProjectScan(frame.scan, reader.rig(), with_config ? options.projection : pdlvo::ProjectionOptions()),
          selection);
      // With a config, the odometry's share of its selection: every n-th point.
      const int share = points_given || !with_config ? FLAGS_points : options.ba_points_per_keyframe;
      const int stride = with_config ? std::max<int>(1, static_cast<int>(selected.size()) / share) : 1;
      for (std::size_t p = 0; p < selected.size(); p += stride) k.points.push_back(selected[p]);
      ba.AddKeyframe(std::move(k));
      std::fprintf(stderr, "\rpdlvo_ba: keyframe %zu/%zu loaded", i + 1, frames.size());
    }
    std::fprintf(stderr, "\n");
    const Error before = RelativeError(ba, gt);
    pdlvo::WindowBAStats stats = ba.Optimize();
    int iterations = stats.iterations;
    double time_ms = stats.build_ms + stats.solve_ms, marginalization_ms = 0.0;
    std::printf("window BA: %d blocks, cost %.4g -> %.4g, %d iterations, build %.1f ms, solve %.1f ms\n",
                stats.residuals, stats.initial_cost, stats.final_cost, stats.iterations, stats.build_ms,
                stats.solve_ms);
    for (int k = 0; k < FLAGS_marginalize; ++k) {
      const int id = ba.keyframes().front().id;
      const double ms = ba.Marginalize(id);
      marginalization_ms += ms;
      stats = ba.Optimize();
      iterations += stats.iterations;
      time_ms += stats.build_ms + stats.solve_ms;
      std::printf("marginalised keyframe %d (%.1f ms, prior rank %d); re-solved: %d iterations\n", id, ms,
                  ba.prior()->rank(), stats.iterations);
    }
    const Error after = RelativeError(ba, gt);
    std::printf("error before: %.4f m %.4f deg; after: %.4f m %.4f deg (RMSE over keyframes, relative to the first)\n",
                before.trans_m, before.rot_deg, after.trans_m, after.rot_deg);
    const std::vector<KeyframeError> keyframe_errors = KeyframeErrors(ba, gt);
    for (const KeyframeError& e : keyframe_errors)
      std::printf("  keyframe %d: %.4f m, %.4f deg off; length ratio %.5f\n", e.id, e.trans_m, e.rot_deg,
                  e.length_ratio);
    if (!FLAGS_json.empty()) {
      pdlvo::JsonObjectWriter json;
      json.AddObject("before", ErrorJson(before));
      json.AddObject("after", ErrorJson(after));
      json.AddInteger("iterations", iterations);
      json.AddNumber("time_ms", time_ms);
      json.AddNumber("marginalization_ms", marginalization_ms);
      std::vector<pdlvo::JsonObjectWriter> per_keyframe;
      for (const KeyframeError& e : keyframe_errors) {
        pdlvo::JsonObjectWriter k;
        k.AddInteger("id", e.id);
        k.AddNumber("trans_err_m", e.trans_m);
        k.AddNumber("rot_err_deg", e.rot_deg);
        k.AddNumber("length_ratio", e.length_ratio);
        per_keyframe.push_back(k);
      }
      json.AddObjectArray("keyframes", per_keyframe);
      json.WriteFile(FLAGS_json);
    }
    return 0;
  });
}
