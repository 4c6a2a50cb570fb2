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
  const std::size_t n = values.size();
  // Four running maxima, not one: each waits only on its own last step (a
  // max of finite values is exact in any order).
  std::array<float, 4> maxima;
  maxima.fill(values[0]);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int k = 0; k < 4; ++k) maxima[k] = std::max(maxima[k], values[i + k]);
  for (; i < n; ++i) maxima[0] = std::max(maxima[0], values[i]);
  const float max = *std::max_element(maxima.begin(), maxima.end());
  if (!(max > 0.0f)) return max;  // all zero
  const float scale = kBins / max;
  // Monotonic in v, so the bins keep the order of the values.
  const auto bin = [scale](float v) { return std::min(kBins - 1, static_cast<int>(v * scale)); };
  // Four interleaved histograms: runs of values in one bin (most of a block's
  // gradients are small) would otherwise wait on each other's increments.
  std::array<std::array<std::size_t, kBins>, 4> counts{};
  for (i = 0; i + 4 <= n; i += 4)
    for (int k = 0; k < 4; ++k) ++counts[k][bin(values[i + k])];
  for (; i < n; ++i) ++counts[0][bin(values[i])];
  std::array<std::size_t, kBins> count{};
  for (int b = 0; b < kBins; ++b) count[b] = counts[0][b] + counts[1][b] + counts[2][b] + counts[3][b];
  int median_bin = 0;
  std::size_t below = 0;  // values in the bins before median_bin
  while (below + count[median_bin] <= rank) below += count[median_bin++];
  // Without a branch: which values share the median's bin is data, not a
  // pattern the processor can predict.
  scratch->resize(n);
  std::size_t kept = 0;
  for (float v : values) {
    (*scratch)[kept] = v;
    kept += bin(v) == median_bin;
  }
  scratch->resize(kept);
  std::nth_element(scratch->begin(), scratch->begin() + (rank - below), scratch->end());
  return (*scratch)[rank - below];
}

}  // namespace pdlvo
