#pragma once
// The body of every fuzz target: hand the fuzzer's bytes to a parser. The
// parser's contract is to return a valid object or throw InputError; any other
// exception escapes and libFuzzer reports it as a crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/errors.h"

namespace pdlvo::fuzz {

template <typename Parse>
int ParseOrReject(const std::uint8_t* data, std::size_t size, Parse parse) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    parse(bytes);
  } catch (const InputError&) {
    // Rejected with a message: what the contract asks for.
  }
  return 0;
}

}  // namespace pdlvo::fuzz
