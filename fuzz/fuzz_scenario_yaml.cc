// Scenario YAML (its rig is read relative to data/scenarios).
#include "synthetic/scenario.h"
#include "parse_or_reject.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pdlvo::fuzz::ParseOrReject(data, size, [](const std::string& bytes) {
    pdlvo::synthetic::ParseScenarioYaml(bytes, "scenario.yaml", PDLVO_SCENARIO_DIR);
  });
}
