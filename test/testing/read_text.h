#pragma once
// The text of a file that the code under test wrote: "" when it is missing,
// so that a test asserts on what is there rather than failing to read it.
#include <fstream>
#include <sstream>
#include <string>

namespace pdlvo::testing {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace pdlvo::testing
