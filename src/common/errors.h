#pragma once
// Errors raised on bad input (files, configs, calibrations). Programmer errors
// use CHECK instead. Tools catch InputError, print its message on one line and
// exit with status 1.
#include <stdexcept>
#include <string>

namespace pdlvo {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// Builds "<file>: <problem>", the form every input error message takes.
inline InputError FileError(const std::string& file, const std::string& problem) {
  return InputError(file + ": " + problem);
}

}  // namespace pdlvo
