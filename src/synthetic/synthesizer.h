#pragma once
// Writes a synthetic sequence in the pdlvo format (docs/design.md 5): images of
// every rig camera, LiDAR sweeps, groundtruth.tum, meta.yaml and, on request,
// ground-truth depth images (16-bit PNG, millimetres, 0 = no surface;
// depth/cam<i>/<index:06d>.png).
#include <functional>
#include <string>

#include "camera/rig.h"
#include "io/sequence.h"
#include "synthetic/scenario.h"

namespace pdlvo::synthetic {

struct SynthesisOptions {
  enum class Format { kPdlvo, kNclt };
  Format format = Format::kPdlvo;  // kNclt: the NCLT layout (nclt_writer.h), session = scenario name
  int frames = -1;      // < 0: the scenario's
  double scale = 1.0;   // shrinks images and intrinsics
  bool write_depth = false;
  ImageFormat image_format = ImageFormat::kPng;  // of the pdlvo layout's images
  int num_threads = 2;
  std::function<void(int done, int total)> progress;  // optional
};

// The rig with images scaled by `scale` (pixel-centre convention) and no
// masks. Raises InputError if an image would shrink below 8 pixels.
Rig ScaleRig(const Rig& rig, double scale);

void SynthesizeSequence(const Scenario& scenario, const std::string& out_dir, const SynthesisOptions& options);

// The frame time of frame k (seconds).
double FrameTime(const Scenario& scenario, int k);

}  // namespace pdlvo::synthetic
