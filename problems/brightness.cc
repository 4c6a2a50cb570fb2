#include "problems/brightness.h"

namespace pdlvo {

Brightness EstimateBrightness(const IntensityPair* samples, int count, const Brightness& previous, double huber_scale,
                              double min_a, double max_a) {
  if (count < kMinBrightnessSamples) return previous;
  Brightness current = previous;
  for (int iteration = 0; iteration < kBrightnessIterations; ++iteration) {
    BrightnessFit fit(current, huber_scale);
    for (int i = 0; i < count; ++i) fit.Add(samples[i].host, samples[i].target);
    current = fit.Next(min_a, max_a);
  }
  return current;
}

}  // namespace pdlvo
