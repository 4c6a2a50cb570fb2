#include "problems/brightness.h"

#include <algorithm>
#include <cmath>

namespace pdlvo {
namespace {

// The fit runs this many reweighted iterations, and needs at least this many
// samples to move from its start.
constexpr int kIterations = 3;
constexpr int kMinSamples = 8;

// One reweighted iteration: samples weighted by Huber (threshold
// huber_scale) on their residual under `current`. Its sums stay in
// registers while the samples stream past.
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
  // too flat to tell it, and stays within [min_a, max_a].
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

}  // namespace

Brightness EstimateBrightness(const IntensityPair* samples, int count, const Brightness& previous, double huber_scale,
                              double min_a, double max_a) {
  if (count < kMinSamples) return previous;
  Brightness current = previous;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    BrightnessFit fit(current, huber_scale);
    for (int i = 0; i < count; ++i) fit.Add(samples[i].host, samples[i].target);
    current = fit.Next(min_a, max_a);
  }
  return current;
}

}  // namespace pdlvo
