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
// huber_scale) on their residual under `current`. The sums run in kLanes
// interleaved partial sums, so that consecutive samples do not wait for each
// other's additions and the lanes map onto vector registers; the weight is
// min(1, huber_scale / |r|) without a branch.
class BrightnessFit {
 public:
  BrightnessFit(const Brightness& current, double huber_scale) : current_(current), huber_scale_(huber_scale) {}

  void Add(const IntensityPair* samples, int count) {
    int i = 0;
    for (; i + kLanes <= count; i += kLanes) {
      for (int k = 0; k < kLanes; ++k) AddToLane(k, samples[i + k]);
    }
    for (int k = 0; i < count; ++i, ++k) AddToLane(k, samples[i]);
  }

  // The weighted least-squares estimate; a is kept where the host values are
  // too flat to tell it, and stays within [min_a, max_a].
  Brightness Next(double min_a, double max_a) const {
    double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    for (int k = 0; k < kLanes; ++k) {
      sw += sw_[k];
      sx += sx_[k];
      sy += sy_[k];
      sxx += sxx_[k];
      sxy += sxy_[k];
    }
    const double mean_x = sx / sw, mean_y = sy / sw;
    const double var_x = sxx / sw - mean_x * mean_x;
    const double cov_xy = sxy / sw - mean_x * mean_y;
    Brightness next = current_;
    if (var_x > 25.0) {  // host intensities spread by more than ~5 levels
      next.a = std::clamp(cov_xy / var_x, min_a, max_a);
    }
    next.b = mean_y - next.a * mean_x;
    return next;
  }

 private:
  static constexpr int kLanes = 2;

  void AddToLane(int k, const IntensityPair& s) {
    const double abs_r = std::abs(s.target - (current_.a * s.host + current_.b));
    const double w = huber_scale_ / std::max(abs_r, huber_scale_);  // exactly 1 within the threshold
    sw_[k] += w;
    sx_[k] += w * s.host;
    sy_[k] += w * s.target;
    sxx_[k] += w * s.host * s.host;
    sxy_[k] += w * s.host * s.target;
  }

  Brightness current_;
  double huber_scale_;
  double sw_[kLanes] = {}, sx_[kLanes] = {}, sy_[kLanes] = {}, sxx_[kLanes] = {}, sxy_[kLanes] = {};
};

}  // namespace

Brightness EstimateBrightness(const IntensityPair* samples, int count, const Brightness& previous, double huber_scale,
                              double min_a, double max_a) {
  if (count < kMinSamples) return previous;
  Brightness current = previous;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    BrightnessFit fit(current, huber_scale);
    fit.Add(samples, count);
    current = fit.Next(min_a, max_a);
  }
  return current;
}

}  // namespace pdlvo
