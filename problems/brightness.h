#pragma once
// Brightness compensation between a host and a target image (docs/design.md 4.2):
// target ~ a * host + b, estimated in closed form by robustly weighted least
// squares over the current inliers' pattern intensities.
#include <vector>

namespace pdlvo {

struct Brightness {
  double a = 1.0;
  double b = 0.0;
};

struct IntensityPair {
  double host;
  double target;
};

// Huber-weighted (threshold huber_scale on the residual of the previous
// estimate) least squares fit of target = a host + b, starting from
// `previous`. With too few samples or a degenerate spread of host values,
// only b is re-estimated (a kept); a stays within [min_a, max_a].
constexpr double kMinBrightnessGain = 0.33, kMaxBrightnessGain = 3.0;
Brightness EstimateBrightness(const IntensityPair* samples, int count, const Brightness& previous,
                              double huber_scale = 9.0, double min_a = kMinBrightnessGain,
                              double max_a = kMaxBrightnessGain);
inline Brightness EstimateBrightness(const std::vector<IntensityPair>& samples, const Brightness& previous,
                                     double huber_scale = 9.0, double min_a = kMinBrightnessGain,
                                     double max_a = kMaxBrightnessGain) {
  return EstimateBrightness(samples.data(), static_cast<int>(samples.size()), previous, huber_scale, min_a, max_a);
}

}  // namespace pdlvo
