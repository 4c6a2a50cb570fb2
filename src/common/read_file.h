#pragma once
// Whole files in memory, for parsers that work on the text or bytes of a file.
#include <string>

namespace pdlvo {

// The whole content of a regular file. Raises InputError naming the file when
// it does not exist, is not a regular file or cannot be read.
std::string ReadFileBytes(const std::string& path);

}  // namespace pdlvo
