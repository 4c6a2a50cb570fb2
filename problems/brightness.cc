#include "problems/brightness.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace pdlvo {
namespace {

// The fit runs this many reweighted iterations, and needs at least this many
// samples to move from its start.
constexpr int kIterations = 3;
constexpr int kMinSamples = 8;

// One reweighted iteration: samples weighted by Huber (threshold
// huber_scale) on their residual under `current`. The sums run in two
// interleaved lanes (samples 2i and 2i + 1), held as Eigen::Array2d so that
// both lanes share each vector instruction and consecutive samples do not
// wait for each other's additions; the weight is min(1, huber_scale / |r|)
// without a branch.
class BrightnessFit {
 public:
  BrightnessFit(const Brightness& current, double huber_scale) : current_(current), huber_scale_(huber_scale) {}

  void Add(const double* host, const double* target, int count) {
    int i = 0;
    for (; i + 2 <= count; i += 2)
      AddToLanes(Eigen::Map<const Eigen::Array2d>(host + i), Eigen::Map<const Eigen::Array2d>(target + i));
    if (i < count) AddToFirstLane(host[i], target[i]);
  }

  // The weighted least-squares estimate; a is kept where the host values are
  // too flat to tell it, and stays within [min_a, max_a].
  Brightness Next(double min_a, double max_a) const {
    const double sw = sw_.sum(), sx = sx_.sum(), sy = sy_.sum(), sxx = sxx_.sum(), sxy = sxy_.sum();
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
  void AddToLanes(const Eigen::Array2d& host, const Eigen::Array2d& target) {
    const Eigen::Array2d abs_r = (target - (current_.a * host + current_.b)).abs();
    const Eigen::Array2d w = huber_scale_ / abs_r.max(huber_scale_);  // exactly 1 within the threshold
    const Eigen::Array2d wh = w * host;
    sw_ += w;
    sx_ += wh;
    sy_ += w * target;
    sxx_ += wh * host;
    sxy_ += wh * target;
  }

  // The same for one sample, in the first lane.
  void AddToFirstLane(double host, double target) {
    const double abs_r = std::abs(target - (current_.a * host + current_.b));
    const double w = huber_scale_ / std::max(abs_r, huber_scale_);
    const double wh = w * host;
    sw_[0] += w;
    sx_[0] += wh;
    sy_[0] += w * target;
    sxx_[0] += wh * host;
    sxy_[0] += wh * target;
  }

  Brightness current_;
  double huber_scale_;
  Eigen::Array2d sw_ = Eigen::Array2d::Zero(), sx_ = sw_, sy_ = sw_, sxx_ = sw_, sxy_ = sw_;
};

}  // namespace

Brightness EstimateBrightness(const double* host, const double* target, int count, const Brightness& previous,
                              double huber_scale, double min_a, double max_a) {
  if (count < kMinSamples) return previous;
  Brightness current = previous;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    BrightnessFit fit(current, huber_scale);
    fit.Add(host, target, count);
    current = fit.Next(min_a, max_a);
  }
  return current;
}

}  // namespace pdlvo
