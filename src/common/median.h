#pragma once
// The exact median of non-negative values without ordering them all.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace pdlvo {

// The element of rank size / 2 (0-based, in ascending order) of non-empty,
// non-negative, finite `values`: what std::nth_element at size / 2 gives.
// A histogram over [0, max] finds the bin that holds it and only that bin's
// values are ordered (in `scratch`), so a block of gradient magnitudes costs
// three sequential passes instead of nth_element's swaps.
inline float MedianOfNonNegative(const std::vector<float>& values, std::vector<float>* scratch) {
  constexpr int kBins = 64;
  const std::size_t rank = values.size() / 2;
  const float max = *std::max_element(values.begin(), values.end());
  if (!(max > 0.0f)) return max;  // all zero
  const float scale = kBins / max;
  // Monotonic in v, so the bins keep the order of the values.
  const auto bin = [scale](float v) { return std::min(kBins - 1, static_cast<int>(v * scale)); };
  std::array<std::size_t, kBins> count{};
  for (float v : values) ++count[bin(v)];
  int median_bin = 0;
  std::size_t below = 0;  // values in the bins before median_bin
  while (below + count[median_bin] <= rank) below += count[median_bin++];
  scratch->clear();
  for (float v : values)
    if (bin(v) == median_bin) scratch->push_back(v);
  std::nth_element(scratch->begin(), scratch->begin() + (rank - below), scratch->end());
  return (*scratch)[rank - below];
}

}  // namespace pdlvo
