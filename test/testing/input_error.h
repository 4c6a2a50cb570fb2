#pragma once
// The message of the InputError a call raises, for tests of bad input.
#include <functional>
#include <string>

#include "common/errors.h"

namespace pdlvo::testing {

// "no error" when f() raises nothing.
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace pdlvo::testing
