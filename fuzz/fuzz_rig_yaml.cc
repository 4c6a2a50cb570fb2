// rig.yaml (masks are looked for in a folder that does not exist).
#include "camera/rig.h"
#include "parse_or_reject.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pdlvo::fuzz::ParseOrReject(data, size, [](const std::string& bytes) {
    pdlvo::ParseRigYaml(bytes, "rig.yaml", "/nonexistent");
  });
}
