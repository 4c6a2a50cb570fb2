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

}  // namespace
}  // namespace pdlvo
