// frames.csv of a pdlvo sequence.
#include "io/sequence.h"
#include "parse_or_reject.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pdlvo::fuzz::ParseOrReject(data, size, [](const std::string& bytes) {
    pdlvo::ParseFramesCsv(bytes, "frames.csv");
  });
}
