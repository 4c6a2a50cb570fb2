#include "problems/brightness.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/cpu_features.h"

namespace pdlvo {
namespace {

// The fit runs this many reweighted iterations, and needs at least this many
// samples to move from its start.
constexpr int kIterations = 3;
constexpr int kMinSamples = 8;

// One reweighted iteration: samples weighted by Huber (threshold
// huber_scale) on their residual under `current`. The sums run in four
// interleaved lanes (samples 4i .. 4i + 3), so that the lanes share vector
// instructions and consecutive samples do not wait for each other's
// additions; the weight is min(1, huber_scale / |r|) without a branch. The
// division bounds the loop: an AVX2 processor divides four lanes at once
// (AddAvx2), SSE2 two.
class BrightnessFit {
 public:
  BrightnessFit(const Brightness& current, double huber_scale) : current_(current), huber_scale_(huber_scale) {}

  // With `portable`, the portable copy whatever the processor.
  void Add(const double* host, const double* target, int count, [[maybe_unused]] bool portable) {
#if PDLVO_AVX2_COPY
    if (!portable && CpuHasAvx2Fma()) return AddAvx2(host, target, count);
#endif
    AddSamples(host, target, count);
  }

  // The weighted least-squares estimate; a is kept where the host values are
  // too flat to tell it, and stays within [min_a, max_a].
  Brightness Next(double min_a, double max_a) const {
    const double sw = Sum(sw_), sx = Sum(sx_), sy = Sum(sy_), sxx = Sum(sxx_), sxy = Sum(sxy_);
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
  static double Sum(const Lanes4d& v) { return (v[0] + v[1]) + (v[2] + v[3]); }

#if PDLVO_AVX2_COPY
  __attribute__((target("avx2,fma"), flatten)) void AddAvx2(const double* host, const double* target, int count) {
    AddSamples(host, target, count);
  }
#endif

  // The sums run in locals: the compiler cannot tell the members from the
  // samples they are summed from, and would keep them in memory.
  __attribute__((always_inline)) void AddSamples(const double* host, const double* target, int count) {
    Lanes4d sw = sw_, sx = sx_, sy = sy_, sxx = sxx_, sxy = sxy_;
    const double a = current_.a, b = current_.b, h = huber_scale_;
    int i = 0;
    for (; i + 4 <= count; i += 4) {
      Lanes4d x, y;
      std::memcpy(&x, host + i, sizeof(Lanes4d));
      std::memcpy(&y, target + i, sizeof(Lanes4d));
      const Lanes4d r = y - (a * x + b);
      const Lanes4d abs_r = r < 0.0 ? -r : r;
      const Lanes4d w = h / (abs_r > h ? abs_r : h);  // exactly 1 within the threshold
      const Lanes4d wx = w * x;
      sw += w;
      sx += wx;
      sy += w * y;
      sxx += wx * x;
      sxy += wx * y;
    }
    // The rest in the first lane.
    for (; i < count; ++i) {
      const double w = h / std::max(std::abs(target[i] - (a * host[i] + b)), h);
      const double wx = w * host[i];
      sw[0] += w;
      sx[0] += wx;
      sy[0] += w * target[i];
      sxx[0] += wx * host[i];
      sxy[0] += wx * target[i];
    }
    sw_ = sw;
    sx_ = sx;
    sy_ = sy;
    sxx_ = sxx;
    sxy_ = sxy;
  }

  Brightness current_;
  double huber_scale_;
  Lanes4d sw_ = {0.0, 0.0, 0.0, 0.0}, sx_ = sw_, sy_ = sw_, sxx_ = sw_, sxy_ = sw_;
};

Brightness Estimate(const double* host, const double* target, int count, const Brightness& previous,
                    double huber_scale, double min_a, double max_a, bool portable) {
  if (count < kMinSamples) return previous;
  Brightness current = previous;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    BrightnessFit fit(current, huber_scale);
    fit.Add(host, target, count, portable);
    current = fit.Next(min_a, max_a);
  }
  return current;
}

}  // namespace

Brightness EstimateBrightness(const double* host, const double* target, int count, const Brightness& previous,
                              double huber_scale, double min_a, double max_a) {
  return Estimate(host, target, count, previous, huber_scale, min_a, max_a, false);
}

Brightness PortableEstimateBrightness(const double* host, const double* target, int count,
                                      const Brightness& previous, double huber_scale, double min_a, double max_a) {
  return Estimate(host, target, count, previous, huber_scale, min_a, max_a, true);
}

}  // namespace pdlvo
