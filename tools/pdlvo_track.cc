// Tracks one frame against a keyframe over all camera pairs.
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include "common/errors.h"
#include "common/json_writer.h"
#include "common/yaml_util.h"
#include "dataset_flags.h"
#include "factors/loss_factory.h"
#include "geometry/trajectory.h"
#include "odometry/frame_pair_tracking.h"
#include "odometry/odometry_config.h"
#include "problems/tracking_problem.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Required.");
DEFINE_int32(keyframe, 0, "Keyframe number (0-based position among the dataset's frames); its LiDAR scan gives the\n"
                          "depths.");
DEFINE_int32(frame, 1, "Frame to track against the keyframe.");
DEFINE_string(init, "identity", "Initial T_cur_kf: identity, gt (ground truth), or constant_velocity (the ground-truth "
                                "motion of the same gap before the keyframe).");
DEFINE_double(perturb_rot_deg, 0.0, "Perturb the initial guess by a random rotation of this angle (degrees).");
DEFINE_double(perturb_trans_m, 0.0, "Perturb the initial guess by a random translation of this length (m).");
DEFINE_int32(seed, 1, "Seed of the perturbation.");
DEFINE_double(init_translation_scale, 1.0,
              "Scale the initial guess's translation by this factor (after --init, before the perturbation): "
              "0.98 starts 2% short along the motion, to see whether tracking finds the length. With --twist=init "
              "the capture-time motion is scaled with it; --twist=gt keeps that motion the truth's.");
DEFINE_bool(cross_view, true, "Use all keyframe-camera x current-camera pairs (false: same camera only).");
DEFINE_string(cameras, "all", "Cameras to use: all, or a list such as 0,2.");
DEFINE_string(loss, "huber", "Robust loss: huber, cauchy, tukey, soft_l1, arctan, trivial.");
DEFINE_double(loss_scale, 9.0, "Loss scale per pattern pixel (intensity units).");
DEFINE_int32(points, 2000, "Keyframe points for the whole rig.");
DEFINE_string(twist, "init",
              "The body's motion that places cameras with a time offset (rig.yaml time_offset_s) at their capture "
              "time and deskews scans with per-point times, for both frames: init (the initial guess over the "
              "time between the two frames), gt (the ground truth over the step before each frame) or none.");
DEFINE_bool(guesses, false,
            "Try the odometry's initial guesses in its order, taking the initial guess as the last step's motion "
            "and the keyframe as the previous frame: the guess, the keyframe, the guess turned by 2 degrees "
            "either way about each axis, half and twice the guess (exact repeats left out). The first whose RMSE is "
            "at most good_rmse (--config's, else 12) wins, else the success with the lowest RMSE, else the last "
            "failure; --json's \"guess\" gives its place in that list.");
DEFINE_string(json, "", "Write the result as JSON to this file.");
DEFINE_string(config, "",
              "Odometry config (YAML, as pdlvo_run --config; {} for the odometry's defaults): tracking takes its "
              "tracking, selection, projection and pyramid sections; --cross_view, --cameras, --loss, --loss_scale "
              "and --points override them when given.");

namespace {

Eigen::Isometry3d GroundTruthMotion(const pdlvo::Dataset& reader, int keyframe, int frame) {
  if (!reader.ground_truth()) throw pdlvo::InputError(reader.dir() + ": this needs ground truth");
  const auto& gt = *reader.ground_truth();
  if (keyframe < 0 || frame < 0 || keyframe >= static_cast<int>(gt.size()) || frame >= static_cast<int>(gt.size()))
    throw pdlvo::InputError(reader.dir() + ": the ground truth has no pose for these frames");
  return gt[frame].T_w_b.inverse() * gt[keyframe].T_w_b;
}

// The twist of frame `index` from the ground truth: over the step before it
// (after it, for the first frame).
pdlvo::Vector6d GroundTruthTwist(const pdlvo::Dataset& reader, int index) {
  GroundTruthMotion(reader, index, index);  // checks that the pose exists
  const auto& gt = *reader.ground_truth();
  if (gt.size() < 2) return pdlvo::Vector6d::Zero();
  return index > 0 ? pdlvo::TwistBetween(gt[index - 1], gt[index]) : pdlvo::TwistBetween(gt[0], gt[1]);
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(
      &argc, &argv,
      "pdlvo_track --sequence=DIR [--format=auto|pdlvo|kitti|nclt] --keyframe=I --frame=J\n"
      "            [--init=identity|gt|constant_velocity] [--init_translation_scale=1]\n"
      "            [--perturb_rot_deg=X --perturb_trans_m=Y --seed=S] [--cross_view=true|false]\n"
      "            [--cameras=all|0,2,...] [--loss=huber --loss_scale=9] [--twist=init|gt|none] [--config=FILE]\n"
      "            [--points=2000] [--guesses] [--json=FILE]\n"
      "Selects the keyframe's points with LiDAR depth, tracks frame J against keyframe I with photometric\n"
      "residuals between all camera pairs, prints T_cur_kf and, with ground truth, its error.",
      {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  return pdlvo::tools::RunTool("pdlvo_track", [] {
    if (FLAGS_sequence.empty()) throw pdlvo::InputError("--sequence is required (see --help)");
    if (FLAGS_twist != "init" && FLAGS_twist != "gt" && FLAGS_twist != "none")
      throw pdlvo::InputError("--twist must be init, gt or none, not '" + FLAGS_twist + "'");
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(FLAGS_sequence);
    pdlvo::tools::ReportDataset(*dataset, "pdlvo_track");
    const pdlvo::Dataset& reader = *dataset;
    const pdlvo::Rig& rig = reader.rig();
    const bool with_config = !FLAGS_config.empty();
    const pdlvo::OdometryOptions config =
        with_config ? pdlvo::ReadOdometryConfig(FLAGS_config) : pdlvo::OdometryOptions();
    // Without a config every flag applies; with one, those given.
    const auto applies = [with_config](const char* flag) {
      return !with_config || !gflags::GetCommandLineFlagInfoOrDie(flag).is_default;
    };
    pdlvo::TrackingOptions options = with_config ? config.tracking : pdlvo::TrackingOptions();
    options.coarse_level_statistics = true;  // printed per level below
    if (applies("cross_view")) options.cross_view = FLAGS_cross_view;
    if (applies("loss")) options.loss = FLAGS_loss;
    if (applies("loss_scale")) options.loss_scale = FLAGS_loss_scale;
    if (applies("cameras")) {
      options.cameras.clear();
      if (FLAGS_cameras != "all") options.cameras = pdlvo::tools::ParseIntList(FLAGS_cameras, "cameras");
    }
    for (int c : options.cameras)
      if (c < 0 || c >= rig.num_cameras())
        throw pdlvo::InputError(std::string(applies("cameras") ? "--cameras" : FLAGS_config + ": tracking.cameras") +
                                ": " + std::to_string(c) + " is not a camera of the rig (0.." +
                                std::to_string(rig.num_cameras() - 1) + ")");
    pdlvo::MakeLoss(options.loss, options.loss_scale);  // a bad name fails here, with the valid ones
    Eigen::Isometry3d init = Eigen::Isometry3d::Identity();
    if (FLAGS_init == "gt") {
      init = GroundTruthMotion(reader, FLAGS_keyframe, FLAGS_frame);
    } else if (FLAGS_init == "constant_velocity") {
      const int gap = FLAGS_frame - FLAGS_keyframe;
      init = GroundTruthMotion(reader, FLAGS_keyframe - gap, FLAGS_keyframe);
    } else if (FLAGS_init != "identity") {
      throw pdlvo::InputError("--init must be identity, gt or constant_velocity, not '" + FLAGS_init + "'");
    }
    if (!(FLAGS_init_translation_scale > 0.0) || !std::isfinite(FLAGS_init_translation_scale))
      throw pdlvo::InputError("--init_translation_scale must be positive, not " +
                              pdlvo::ExactNumberText(FLAGS_init_translation_scale));
    init.translation() *= FLAGS_init_translation_scale;
    if (FLAGS_perturb_rot_deg > 0.0 || FLAGS_perturb_trans_m > 0.0) {
      std::mt19937 rng(FLAGS_seed);
      std::normal_distribution<double> n(0.0, 1.0);
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      init = init * pdlvo::MakeIsometry(pdlvo::SO3ExpQuaternion(FLAGS_perturb_rot_deg * M_PI / 180.0 * axis),
                                        FLAGS_perturb_trans_m * dir);
    }
    const pdlvo::Frame keyframe = reader.ReadFrame(FLAGS_keyframe);
    const pdlvo::Frame frame = reader.ReadFrame(FLAGS_frame);
    pdlvo::FramePairMotion motion;
    motion.capture_times = FLAGS_twist != "none";
    if (FLAGS_twist == "init") {
      // init = T_cur_kf: the body moved by init^-1 between the two frames.
      motion.twist_keyframe = motion.twist_frame = pdlvo::TwistBetween(
          {keyframe.timestamp, Eigen::Isometry3d::Identity()}, {frame.timestamp, init.inverse()});
    } else if (FLAGS_twist == "gt") {
      motion.twist_keyframe = GroundTruthTwist(reader, FLAGS_keyframe);
      motion.twist_frame = GroundTruthTwist(reader, FLAGS_frame);
    }
    pdlvo::OdometryOptions pair_options = config;
    pair_options.tracking = options;
    pair_options.selection = with_config ? config.selection : pdlvo::SelectionOptions();
    if (applies("points")) pair_options.selection.target_total = FLAGS_points;
    pair_options.projection = with_config ? config.projection : pdlvo::ProjectionOptions();
    pair_options.pyramid = with_config ? config.pyramid : pdlvo::PyramidOptions();
    const pdlvo::TrackingResult r =
        pdlvo::TrackFramePair(rig, keyframe, frame, motion, init, pair_options, FLAGS_guesses);

    const Eigen::Vector3d t = r.T_cur_kf.translation();
    const Eigen::Quaterniond q(r.T_cur_kf.linear());
    std::printf("%s%s\nT_cur_kf (frame times): t = [%.5f %.5f %.5f] m, q = [%.6f %.6f %.6f %.6f] (x y z w)\n",
                r.success ? "tracking succeeded" : "tracking FAILED: ", r.failure.c_str(), t.x(), t.y(), t.z(), q.x(),
                q.y(), q.z(), q.w());
    std::printf(
        "rmse %.3f over %d blocks (%.1f%% inliers, %.1f%% of the same-camera ones), %d iterations, %.1f ms; "
        "explained variance %.3f\n",
        r.rmse, r.residuals, 100.0 * r.inlier_fraction, 100.0 * r.same_camera_inlier_fraction, r.iterations,
        r.time_ms, r.explained_variance);
    if (FLAGS_guesses) std::printf("from guess %d (0: the initial guess)\n", r.guess);
    for (const auto& l : r.levels)
      std::printf("  level %d: %5d blocks, rmse %7.3f, %2d iterations, %.1f ms (select %.1f, brightness %.1f, build "
                  "%.1f, evaluate %.1f, linear solve %.1f, rest of the solver %.1f)\n",
                  l.level, l.residuals, l.rmse, l.iterations, l.time_ms, l.select_ms, l.brightness_ms, l.build_ms,
                  l.evaluate_ms, l.linear_solve_ms, l.solver_other_ms);
    // Per (keyframe camera, current camera): rows are keyframe cameras.
    const auto print_pairs = [](const char* title, const Eigen::MatrixXd& m, const char* format) {
      std::printf("%s per (keyframe camera, current camera):\n", title);
      for (int j = 0; j < m.rows(); ++j) {
        std::printf(" ");
        for (int l = 0; l < m.cols(); ++l) std::printf(format, m(j, l));
        std::printf("\n");
      }
    };
    print_pairs("blocks", r.pair_residuals.cast<double>(), " %5.0f");
    print_pairs("rmse", r.pair_rmse, " %5.1f");
    print_pairs("inliers %", 100.0 * r.pair_inlier_fraction, " %5.0f");
    pdlvo::JsonObjectWriter json;
    json.AddBool("success", r.success);
    const Eigen::Vector3d t_cur_kf = r.T_cur_kf.translation();
    json.AddRaw("t_cur_kf_m", "[" + pdlvo::ExactNumberText(t_cur_kf.x()) + ", " + pdlvo::ExactNumberText(t_cur_kf.y()) +
                                  ", " + pdlvo::ExactNumberText(t_cur_kf.z()) + "]");
    if (reader.ground_truth()) {
      const Eigen::Isometry3d d = GroundTruthMotion(reader, FLAGS_keyframe, FLAGS_frame).inverse() * r.T_cur_kf;
      const double trans = d.translation().norm();
      const double rot = pdlvo::SO3Log(Eigen::Matrix3d(d.linear())).norm() * 180.0 / M_PI;
      std::printf("error against ground truth: %.4f m, %.4f deg\n", trans, rot);
      json.AddNumber("trans_err_m", trans);
      json.AddNumber("rot_err_deg", rot);
    }
    json.AddInteger("guess", r.guess);
    json.AddInteger("iterations", r.iterations);
    json.AddNumber("time_ms", r.time_ms);
    json.AddNumber("rmse", r.rmse);
    json.AddNumber("inlier_fraction", r.inlier_fraction);
    json.AddNumber("same_camera_inlier_fraction", r.same_camera_inlier_fraction);
    json.AddNumber("explained_variance", r.explained_variance);
    const auto json_pairs = [](const Eigen::MatrixXd& m) {
      std::string text = "[";
      for (int j = 0; j < m.rows(); ++j) {
        text += j == 0 ? "[" : ", [";
        for (int l = 0; l < m.cols(); ++l) text += (l == 0 ? "" : ", ") + pdlvo::ExactNumberText(m(j, l));
        text += "]";
      }
      return text + "]";
    };
    json.AddRaw("pair_residuals", json_pairs(r.pair_residuals.cast<double>()));
    json.AddRaw("pair_rmse", json_pairs(r.pair_rmse));
    json.AddRaw("pair_inlier_fraction", json_pairs(r.pair_inlier_fraction));
    if (!FLAGS_json.empty()) json.WriteFile(FLAGS_json);
    return r.success ? 0 : 2;
  });
}
