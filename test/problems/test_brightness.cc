#include "problems/brightness.h"

#include <gtest/gtest.h>

#include <random>

namespace pdlvo {
namespace {

TEST(Brightness, RecoversAffineChangeDespiteOutliers) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> host(20, 230);
  std::normal_distribution<double> noise(0, 2);
  std::vector<double> hosts, targets;
  for (int i = 0; i < 2000; ++i) {
    const double h = host(rng);
    double t = 1.3 * h - 12.0 + noise(rng);
    if (i % 10 == 0) t = 255.0;  // 10% outliers (e.g. occlusions)
    hosts.push_back(h);
    targets.push_back(t);
  }
  const Brightness b = EstimateBrightness(hosts, targets, Brightness{});
  EXPECT_NEAR(b.a, 1.3, 0.02);
  EXPECT_NEAR(b.b, -12.0, 2.0);
}

TEST(Brightness, FewOrFlatSamplesKeepTheGain) {
  const Brightness previous{1.2, 5.0};
  EXPECT_EQ(EstimateBrightness({10.0}, {20.0}, previous).a, 1.2);
  const Brightness b = EstimateBrightness(std::vector<double>(100, 100.0), std::vector<double>(100, 130.0), previous);
  EXPECT_EQ(b.a, 1.2);
  EXPECT_NEAR(b.b, 130.0 - 120.0, 1e-9);
}

TEST(Brightness, EverySampleCountsWhateverItsPlace) {
  // A count that is no multiple of the fit's four lanes: the last three samples are left over.
  std::vector<double> hosts, targets;
  for (int i = 0; i < 11; ++i) {
    hosts.push_back(20.0 + 17.0 * i);
    targets.push_back(0.8 * hosts.back() + 7.0);
  }
  const Brightness exact = EstimateBrightness(hosts, targets, Brightness{});
  EXPECT_NEAR(exact.a, 0.8, 1e-9);
  EXPECT_NEAR(exact.b, 7.0, 1e-9);
  // The last sample 5 levels brighter (within the Huber threshold) moves the fit.
  targets.back() += 5.0;
  const Brightness moved = EstimateBrightness(hosts, targets, Brightness{});
  EXPECT_GT(moved.a, exact.a + 1e-3);
  // The same samples in reverse order give the same fit.
  const Brightness again = EstimateBrightness(std::vector<double>(hosts.rbegin(), hosts.rend()),
                                              std::vector<double>(targets.rbegin(), targets.rend()), Brightness{});
  EXPECT_NEAR(again.a, moved.a, 1e-12);
  EXPECT_NEAR(again.b, moved.b, 1e-9);
}

// The copy chosen for this processor (AVX2/FMA where it has them) and the
// portable one fit the same brightness, over counts with every remainder of
// the fit's four lanes.
TEST(Brightness, ProcessorSpecificAndPortableCopiesAgree) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> host(10, 240), unit(0, 1);
  std::normal_distribution<double> noise(0, 4);
  for (int count : {400, 401, 402, 403}) {
    std::vector<double> hosts, targets;
    for (int i = 0; i < count; ++i) {
      hosts.push_back(host(rng));
      targets.push_back(unit(rng) < 0.15 ? 255.0 * unit(rng) : 0.9 * hosts.back() + 8.0 + noise(rng));
    }
    const Brightness start{1.1, -3.0};
    const Brightness chosen = EstimateBrightness(hosts, targets, start);
    const Brightness portable = PortableEstimateBrightness(hosts.data(), targets.data(), count, start);
    EXPECT_NEAR(chosen.a, 0.9, 0.05) << count;  // the fit worked, the outliers down-weighted
    EXPECT_NEAR(chosen.a, portable.a, 1e-12) << count;
    EXPECT_NEAR(chosen.b, portable.b, 1e-9) << count;
  }
}

}  // namespace
}  // namespace pdlvo
