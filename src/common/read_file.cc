#include "common/read_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/errors.h"

namespace pdlvo {

std::string ReadFileBytes(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw FileError(path, std::filesystem::exists(path, error) ? "not a regular file" : "cannot open file (does not exist)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  return bytes.str();
}

}  // namespace pdlvo
