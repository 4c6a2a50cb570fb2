#pragma once
// Numbers in text files and flags: one token, read whole, as a finite double.
#include <optional>
#include <string>

namespace pdlvo {

// The value of `token` when all of it is a finite number; std::nullopt for
// trailing characters, an empty token, NaN, infinities or out-of-range values.
std::optional<double> ParseFiniteNumber(const std::string& token);

}  // namespace pdlvo
