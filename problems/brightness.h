#pragma once
// Brightness compensation between a host and a target image (docs/design.md 4.2):
// target ~ a * host + b, estimated in closed form by robustly weighted least
// squares over the current inliers' pattern intensities.
#include <algorithm>
#include <cmath>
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

// The fit runs this many reweighted iterations, and needs at least this many
// samples to move from its start.
constexpr int kBrightnessIterations = 3;
constexpr int kMinBrightnessSamples = 8;

// One reweighted iteration of the fit: samples are weighted by Huber
// (threshold huber_scale) on their residual under `current`.
class BrightnessFit {
 public:
  BrightnessFit(const Brightness& current, double huber_scale) : current_(current), huber_scale_(huber_scale) {}

  void Add(double host, double target) {
    const double abs_r = std::abs(target - (current_.a * host + current_.b));
    const double w = abs_r <= huber_scale_ ? 1.0 : huber_scale_ / abs_r;
    sw_ += w;
    sx_ += w * host;
    sy_ += w * target;
    sxx_ += w * host * host;
    sxy_ += w * host * target;
  }

  // The weighted least-squares estimate; a is kept where the host values are
  // too flat to tell it, and stays within [min_a, max_a]. (Inline, as Add:
  // a fit that never leaves the caller keeps its sums in registers.)
  Brightness Next(double min_a, double max_a) const {
    const double mean_x = sx_ / sw_, mean_y = sy_ / sw_;
    const double var_x = sxx_ / sw_ - mean_x * mean_x;
    const double cov_xy = sxy_ / sw_ - mean_x * mean_y;
    Brightness next = current_;
    if (var_x > 25.0) {  // host intensities spread by more than ~5 levels
      next.a = std::clamp(cov_xy / var_x, min_a, max_a);
    }
    next.b = mean_y - next.a * mean_x;
    return next;
  }

 private:
  Brightness current_;
  double huber_scale_;
  double sw_ = 0.0, sx_ = 0.0, sy_ = 0.0, sxx_ = 0.0, sxy_ = 0.0;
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
