#pragma once
// Brightness compensation between a host and a target image (docs/design.md 4.2):
// target ~ a * host + b, estimated in closed form by robustly weighted least
// squares over the current inliers' pattern intensities.
#include <glog/logging.h>

#include <vector>

namespace pdlvo {

struct Brightness {
  double a = 1.0;
  double b = 0.0;
};

// Huber-weighted (threshold huber_scale on the residual of the previous
// estimate) least squares fit of target = a host + b over `count` samples
// (host[i], target[i]: one pattern pixel's intensities in the two images),
// starting from `previous`. With too few samples or a degenerate spread of
// host values, only b is re-estimated (a kept); a stays within [min_a, max_a].
constexpr double kMinBrightnessGain = 0.33, kMaxBrightnessGain = 3.0;
Brightness EstimateBrightness(const double* host, const double* target, int count, const Brightness& previous,
                              double huber_scale = 9.0, double min_a = kMinBrightnessGain,
                              double max_a = kMaxBrightnessGain);
inline Brightness EstimateBrightness(const std::vector<double>& host, const std::vector<double>& target,
                                     const Brightness& previous, double huber_scale = 9.0,
                                     double min_a = kMinBrightnessGain, double max_a = kMaxBrightnessGain) {
  CHECK_EQ(host.size(), target.size()) << "every host intensity needs its target intensity";
  return EstimateBrightness(host.data(), target.data(), static_cast<int>(host.size()), previous, huber_scale, min_a,
                            max_a);
}

// The same fit from its portable copy, whatever the processor: on x86-64
// with AVX2 and FMA, EstimateBrightness runs a copy compiled for them
// (common/cpu_features.h), which differs from this one by rounding only.
Brightness PortableEstimateBrightness(const double* host, const double* target, int count,
                                      const Brightness& previous, double huber_scale = 9.0,
                                      double min_a = kMinBrightnessGain, double max_a = kMaxBrightnessGain);

}  // namespace pdlvo
