// PCD scans: ascii, binary and binary_compressed.
#include "lidar/lidar_scan_io.h"
#include "parse_or_reject.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return pdlvo::fuzz::ParseOrReject(data, size, [](const std::string& bytes) {
    pdlvo::ParsePcdScan(bytes, "scan.pcd");
  });
}
