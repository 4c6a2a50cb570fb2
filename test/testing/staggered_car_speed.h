#pragma once
// car_speed at half size, 18 frames, its cameras triggered 10, 30, 50, 70
// and 90 ms before the frame time, without motion blur: at frames 16-17 the
// car runs at about 8 m/s, and the latest trigger is 0.7 m from the frame's
// pose. Rendered once per test binary into a temporary folder (seq/ in dir).
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo::testing {

inline constexpr double kStaggeredOffsetsS[] = {-0.01, -0.03, -0.05, -0.07, -0.09};

struct StaggeredCarSpeed {
  StaggeredCarSpeed() {
    synthetic::Scenario scenario = synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/car_speed.yaml");
    scenario.blur_samples = 1;
    for (int c = 0; c < 5; ++c) scenario.rig.cameras.at(c).time_offset_s = kStaggeredOffsetsS[c];
    synthetic::SynthesisOptions options;
    options.frames = 18;
    options.scale = 0.5;
    synthetic::SynthesizeSequence(scenario, dir.File("seq"), options);
  }
  TempDir dir;
};

inline const StaggeredCarSpeed& StaggeredCarSpeedRender() {
  static const StaggeredCarSpeed rendered;
  return rendered;
}

}  // namespace pdlvo::testing
