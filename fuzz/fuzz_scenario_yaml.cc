// Scenario YAML (its rig is read relative to data/scenarios).
#include "parse_or_reject.h"
#include "synthetic/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pdlvo::fuzz::ParseOrReject(data, size, [](const std::string& bytes) {
    pdlvo::synthetic::ParseScenarioYaml(bytes, "scenario.yaml", PDLVO_SCENARIO_DIR);
  });
}
