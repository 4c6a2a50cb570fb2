#include "synthetic/synthesizer.h"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/errors.h"
#include "io/sequence.h"
#include "io/trajectory_io.h"
#include "synthetic/camera_simulator.h"
#include "synthetic/lidar_simulator.h"
#include "synthetic/nclt_writer.h"
#include "synthetic/world.h"

namespace fs = std::filesystem;

namespace pdlvo::synthetic {
namespace {

// The motion starts from rest at t = 0; frames start a little later.
constexpr double kFirstFrameTime = 0.5;
constexpr char kGeneratorVersion[] = "pdlvo_synth 0.1";

void WriteDepthPng(const ImageF& depth, const std::string& path) {
  cv::Mat1w mm(depth.rows, depth.cols);
  for (int y = 0; y < depth.rows; ++y)
    for (int x = 0; x < depth.cols; ++x)
      mm(y, x) = static_cast<uint16_t>(std::clamp(std::round(depth(y, x) * 1000.0), 0.0, 65535.0));
  if (!cv::imwrite(path, mm)) throw FileError(path, "cannot write depth image");
}

void WriteMeta(const Scenario& scenario, const SynthesisOptions& options, int frames, const std::string& path) {
  std::ofstream out(path);
  out << "scenario: " << scenario.name << "\nseed: " << scenario.seed << "\nframes: " << frames
      << "\nscale: " << options.scale << "\nrig: " << scenario.rig_file << "\ngenerator: " << kGeneratorVersion
      << "\n";
  if (!out) throw FileError(path, "cannot write");
}

}  // namespace

double FrameTime(const Scenario& scenario, int k) { return kFirstFrameTime + k / scenario.rate_hz; }

Rig ScaleRig(const Rig& rig, double scale) {
  if (!(scale > 0.0) || scale > 1.0) throw InputError("--scale must be in (0, 1]");
  Rig out = rig;
  for (RigCamera& cam : out.cameras) {
    PinholeCamera& K = cam.intrinsics;
    const int w = static_cast<int>(std::lround(K.width * scale)), h = static_cast<int>(std::lround(K.height * scale));
    if (w < 8 || h < 8) throw InputError("scale " + std::to_string(scale) + " makes camera '" + cam.name + "' smaller than 8 pixels");
    const double sx = static_cast<double>(w) / K.width, sy = static_cast<double>(h) / K.height;
    K.fx *= sx;
    K.fy *= sy;
    K.cx = (K.cx + 0.5) * sx - 0.5;
    K.cy = (K.cy + 0.5) * sy - 0.5;
    K.width = w;
    K.height = h;
    // The synthetic rig sees no occluders of its own: its images need no mask.
    cam.mask_file.clear();
    cam.mask.release();
  }
  return out;
}

void SynthesizeSequence(const Scenario& scenario, const std::string& out_dir, const SynthesisOptions& options) {
  const int frames = options.frames > 0 ? options.frames : scenario.frames;
  const Rig rig = ScaleRig(scenario.rig, options.scale);
  const double last_time = FrameTime(scenario, frames - 1);
  const SmoothTrajectory trajectory(scenario.motion, last_time + 1.0);
  const World world = BuildWorld(scenario.world, trajectory.Path(0.5));
  const Scene& scene = *world.scene;

  const bool nclt = options.format == SynthesisOptions::Format::kNclt;
  std::unique_ptr<SequenceWriter> writer;
  std::unique_ptr<TumTrajectoryWriter> ground_truth;
  std::unique_ptr<NcltWriter> nclt_writer;
  if (nclt) {
    nclt_writer = std::make_unique<NcltWriter>(out_dir, rig, scenario.name);
  } else {
    writer = std::make_unique<SequenceWriter>(out_dir, rig, options.image_format);
    ground_truth = std::make_unique<TumTrajectoryWriter>((fs::path(out_dir) / "groundtruth.tum").string());
  }
  WriteMeta(scenario, options, frames, (fs::path(out_dir) / "meta.yaml").string());
  if (options.write_depth) {
    for (int c = 0; c < rig.num_cameras(); ++c) fs::create_directories(fs::path(out_dir) / "depth" / ("cam" + std::to_string(c)));
  }

  RenderOptions render = scenario.render;
  render.num_threads = options.num_threads;
  std::vector<CameraSensor> sensors;
  sensors.reserve(rig.cameras.size());
  for (int c = 0; c < rig.num_cameras(); ++c) sensors.emplace_back(scenario.sensor, c, scenario.seed);
  const Eigen::Isometry3d T_w_scene = trajectory.T_scene_body(FrameTime(scenario, 0)).inverse();
  const Eigen::Isometry3d T_out_sensor = rig.T_body_lidar.inverse() * scenario.T_body_lidar_sensor;
  auto T_scene_sensor = [&](double t) { return trajectory.T_scene_body(t) * scenario.T_body_lidar_sensor; };

  for (int k = 0; k < frames; ++k) {
    const double t = FrameTime(scenario, k);
    Frame frame;
    frame.index = k;
    frame.timestamp = t;
    for (int c = 0; c < rig.num_cameras(); ++c) {
      const RigCamera& cam = rig.cameras[c];
      const Eigen::Isometry3d T_body_cam = cam.T_cam_body.inverse();
      ImageF radiance, sample, depth;
      const double t_cam = t + cam.time_offset_s;  // the camera's trigger time
      for (int s = 0; s < scenario.blur_samples; ++s) {
        const double ts = scenario.blur_samples == 1
                              ? t_cam
                              : t_cam + scenario.exposure_time_s * (static_cast<double>(s) / (scenario.blur_samples - 1) - 0.5);
        const bool centre = 2 * s + 1 == scenario.blur_samples;
        RenderRadiance(scene, cam.intrinsics, trajectory.T_scene_body(ts) * T_body_cam, render, &sample,
                       centre && options.write_depth ? &depth : nullptr);
        if (s == 0) {
          radiance = sample.clone();
        } else {
          radiance += sample;
        }
      }
      radiance /= static_cast<float>(scenario.blur_samples);
      std::mt19937_64 noise(static_cast<uint64_t>(scenario.seed) * 1000003ULL + static_cast<uint64_t>(k) * 131ULL + c);
      frame.images.push_back(sensors[c].Expose(radiance, scenario.ExposureFactor(c, k), noise));
      if (options.write_depth) {
        char name[32];
        std::snprintf(name, sizeof name, "%06d.png", k);
        WriteDepthPng(depth, (fs::path(out_dir) / "depth" / ("cam" + std::to_string(c)) / name).string());
      }
    }
    std::mt19937_64 lidar_rng(static_cast<uint64_t>(scenario.seed) * 7777777ULL + static_cast<uint64_t>(k));
    frame.scan = SimulateSweep(scene, T_scene_sensor, t, scenario.lidar, scenario.lidar_sweep, T_out_sensor, lidar_rng);
    // Without motion distortion the sweep is as if taken at one instant:
    // per-point times would invite a deskew that has nothing to correct.
    if (!scenario.lidar_sweep.motion_distortion) frame.scan.time.clear();
    const Eigen::Isometry3d T_w_body = T_w_scene * trajectory.T_scene_body(t);
    if (nclt) {
      nclt_writer->WriteFrame(frame, T_w_body);
    } else {
      writer->WriteFrame(frame);
      ground_truth->Append(StampedPose{t, T_w_body});
    }
    if (options.progress) options.progress(k + 1, frames);
  }
}

}  // namespace pdlvo::synthetic
