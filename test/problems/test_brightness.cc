#include "problems/brightness.h"

#include <gtest/gtest.h>

#include <random>

namespace pdlvo {
namespace {

TEST(Brightness, RecoversAffineChangeDespiteOutliers) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> host(20, 230);
  std::normal_distribution<double> noise(0, 2);
  std::vector<IntensityPair> samples;
  for (int i = 0; i < 2000; ++i) {
    const double h = host(rng);
    double t = 1.3 * h - 12.0 + noise(rng);
    if (i % 10 == 0) t = 255.0;  // 10% outliers (e.g. occlusions)
    samples.push_back({h, t});
  }
  const Brightness b = EstimateBrightness(samples, Brightness{});
  EXPECT_NEAR(b.a, 1.3, 0.02);
  EXPECT_NEAR(b.b, -12.0, 2.0);
}

TEST(Brightness, FewOrFlatSamplesKeepTheGain) {
  const Brightness previous{1.2, 5.0};
  EXPECT_EQ(EstimateBrightness({{10, 20}}, previous).a, 1.2);
  std::vector<IntensityPair> flat(100, IntensityPair{100.0, 130.0});
  const Brightness b = EstimateBrightness(flat, previous);
  EXPECT_EQ(b.a, 1.2);
  EXPECT_NEAR(b.b, 130.0 - 120.0, 1e-9);
}

TEST(Brightness, EverySampleCountsWhateverItsPlace) {
  // An odd count: the last sample is left over by the fit's paired sums.
  std::vector<IntensityPair> samples;
  for (int i = 0; i < 11; ++i) samples.push_back({20.0 + 17.0 * i, 0.8 * (20.0 + 17.0 * i) + 7.0});
  const Brightness exact = EstimateBrightness(samples, Brightness{});
  EXPECT_NEAR(exact.a, 0.8, 1e-9);
  EXPECT_NEAR(exact.b, 7.0, 1e-9);
  // The last sample 5 levels brighter (within the Huber threshold) moves the fit.
  samples.back().target += 5.0;
  const Brightness moved = EstimateBrightness(samples, Brightness{});
  EXPECT_GT(moved.a, exact.a + 1e-3);
  // The same samples in reverse order give the same fit.
  std::vector<IntensityPair> reversed(samples.rbegin(), samples.rend());
  const Brightness again = EstimateBrightness(reversed, Brightness{});
  EXPECT_NEAR(again.a, moved.a, 1e-12);
  EXPECT_NEAR(again.b, moved.b, 1e-9);
}

}  // namespace
}  // namespace pdlvo
