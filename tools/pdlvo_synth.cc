// Renders a synthetic panoramic camera + LiDAR sequence with ground truth.
#include <gflags/gflags.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "common/errors.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "tool_common.h"

DEFINE_string(scenario, "data/scenarios/campus_day.yaml", "Scenario file (data/scenarios/*.yaml).");
DEFINE_string(out, "", "Output sequence folder (created). Required.");
DEFINE_int32(frames, -1, "Number of frames (default: the scenario's).");
DEFINE_int32(seed, -1, "Seed of world, motion, noise (default: the scenario's).");
DEFINE_double(scale, 1.0, "Image scale in (0, 1]: shrinks images and intrinsics (0.5 for quick tests).");
DEFINE_bool(write_depth, false, "Also write ground-truth depth: depth/cam<i>/<index>.png, 16-bit, millimetres, 0 = sky.");
DEFINE_int32(num_threads, 2, "Rendering threads (the output does not depend on it).");
DEFINE_string(camera_time_offsets_ms, "",
              "Trigger time of each camera relative to the frame time, in ms, comma-separated, one per rig camera\n"
              "(e.g. -10,-30,-50,-70,-90, as cameras fired while a LiDAR sweeps past them). Each camera's image is\n"
              "rendered at its own time and rig.yaml records the offsets (time_offset_s). Default: the rig's.");
DEFINE_string(image_format, "png",
              "Images of the pdlvo layout: 'png' (compressed) or 'pgm' (raw 8-bit, about 1.7x the disk space of\n"
              "PNG for noisy renders, read without decoding: a 616x808 image in about 0.3 ms against 4-5 ms).");
DEFINE_string(format, "pdlvo", "Output layout: 'pdlvo' (docs/design.md 5) or 'nclt' (the NCLT dataset layout, session =\n"
                               "scenario name; see src/synthetic/nclt_writer.h for its conventions).");

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(
      &argc, &argv,
      "pdlvo_synth --scenario=data/scenarios/NAME.yaml --out=DIR [--frames=N] [--seed=S] [--scale=F] [--write_depth]\n"
      "            [--format=pdlvo|nclt] [--image_format=png|pgm] [--camera_time_offsets_ms=O1,O2,...]\n"
      "Renders a synthetic sequence in the pdlvo format: images of every rig camera, LiDAR sweeps,\n"
      "groundtruth.tum (T_w_body, w = body frame of the first frame) and meta.yaml. Same seed and flags\n"
      "give identical files. Progress goes to stderr.",
      __FILE__);
  return pdlvo::tools::RunTool("pdlvo_synth", [] {
    if (FLAGS_out.empty()) throw pdlvo::InputError("--out is required (see --help)");
    if (FLAGS_num_threads < 1) throw pdlvo::InputError("--num_threads must be at least 1");
    pdlvo::synthetic::Scenario scenario = pdlvo::synthetic::ReadScenarioYaml(FLAGS_scenario);
    if (FLAGS_seed >= 0) {
      scenario.seed = static_cast<unsigned>(FLAGS_seed);
      scenario.world.seed = scenario.seed;
      scenario.motion.seed = scenario.seed;
    }
    if (!FLAGS_camera_time_offsets_ms.empty()) {
      const std::vector<double> offsets =
          pdlvo::tools::ParseDoubleList(FLAGS_camera_time_offsets_ms, "--camera_time_offsets_ms");
      if (static_cast<int>(offsets.size()) != scenario.rig.num_cameras())
        throw pdlvo::InputError("--camera_time_offsets_ms: " + std::to_string(offsets.size()) + " numbers for " +
                                std::to_string(scenario.rig.num_cameras()) + " cameras");
      for (int c = 0; c < scenario.rig.num_cameras(); ++c) {
        if (std::abs(offsets[c]) > 1000.0) throw pdlvo::InputError("--camera_time_offsets_ms: beyond +-1000 ms");
        scenario.rig.cameras[c].time_offset_s = 1e-3 * offsets[c];
      }
    }
    pdlvo::synthetic::SynthesisOptions options;
    if (FLAGS_format == "nclt") {
      if (!FLAGS_camera_time_offsets_ms.empty())
        throw pdlvo::InputError("--camera_time_offsets_ms: the nclt layout has no per-camera capture times");
      options.format = pdlvo::synthetic::SynthesisOptions::Format::kNclt;
      if (FLAGS_image_format != "png") throw pdlvo::InputError("--image_format: the nclt layout has its own images");
    } else if (FLAGS_format != "pdlvo") {
      throw pdlvo::InputError("--format must be pdlvo or nclt, not '" + FLAGS_format + "'");
    }
    options.image_format = pdlvo::ParseImageFormat(FLAGS_image_format, "--image_format");
    options.frames = FLAGS_frames;
    options.scale = FLAGS_scale;
    options.write_depth = FLAGS_write_depth;
    options.num_threads = FLAGS_num_threads;
    const auto start = std::chrono::steady_clock::now();
    options.progress = [start](int done, int total) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\rpdlvo_synth: frame %d/%d (%.2f s/frame)", done, total, s / done);
      if (done == total) std::fprintf(stderr, "\n");
    };
    pdlvo::synthetic::SynthesizeSequence(scenario, FLAGS_out, options);
    std::cout << "wrote " << FLAGS_out << "\n";
    return 0;
  });
}
