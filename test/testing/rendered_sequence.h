#pragma once
// A scenario of data/scenarios rendered into a temporary folder (removed with
// this) and opened as a pdlvo sequence.
#include <memory>
#include <string>

#include "io/sequence.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo::testing {

struct RenderedSequence {
  // `scenario`: a file name of data/scenarios without .yaml, e.g. "campus_day".
  RenderedSequence(const std::string& scenario, int frames, double scale) {
    synthetic::SynthesisOptions options;
    options.frames = frames;
    options.scale = scale;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/" + scenario + ".yaml"),
                                  path(), options);
    reader = std::make_unique<SequenceReader>(path());
  }
  std::string path() const { return dir.File("seq"); }

  TempDir dir;
  std::unique_ptr<SequenceReader> reader;
};

}  // namespace pdlvo::testing
