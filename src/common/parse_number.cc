#include "common/parse_number.h"

#include <cmath>
#include <stdexcept>

namespace pdlvo {

std::optional<double> ParseFiniteNumber(const std::string& token) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(token, &used);
  } catch (const std::logic_error&) {  // invalid_argument, out_of_range
    return std::nullopt;
  }
  if (used != token.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace pdlvo
