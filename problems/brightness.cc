#include "problems/brightness.h"

#include <algorithm>
#include <cmath>

namespace pdlvo {

Brightness EstimateBrightness(const std::vector<IntensityPair>& samples, const Brightness& previous,
                              double huber_scale, double min_a, double max_a) {
  if (samples.size() < 8) return previous;
  Brightness current = previous;
  for (int iteration = 0; iteration < 3; ++iteration) {  // iteratively reweighted
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const IntensityPair& s : samples) {
      const double r = std::abs(s.target - (current.a * s.host + current.b));
      const double w = r <= huber_scale ? 1.0 : huber_scale / r;
      sw += w;
      sx += w * s.host;
      sy += w * s.target;
      sxx += w * s.host * s.host;
      sxy += w * s.host * s.target;
    }
    const double mean_x = sx / sw, mean_y = sy / sw;
    const double var_x = sxx / sw - mean_x * mean_x;
    const double cov_xy = sxy / sw - mean_x * mean_y;
    Brightness next = current;
    if (var_x > 25.0) {  // host intensities spread by more than ~5 levels
      next.a = std::clamp(cov_xy / var_x, min_a, max_a);
    }
    next.b = mean_y - next.a * mean_x;
    current = next;
  }
  return current;
}

}  // namespace pdlvo
