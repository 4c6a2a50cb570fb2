#include "common/median.h"

#include <gtest/gtest.h>

#include <random>

namespace pdlvo {
namespace {

float NthElementMedian(std::vector<float> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

TEST(Median, EqualsNthElementOnRandomTiedAndSkewedValues) {
  std::mt19937 rng(5);
  std::vector<float> scratch;
  for (int trial = 0; trial < 500; ++trial) {
    std::uniform_int_distribution<int> size(1, 1200);
    std::vector<float> values(size(rng));
    switch (trial % 4) {
      case 0: {  // continuous
        std::uniform_real_distribution<float> u(0.0f, 300.0f);
        for (float& v : values) v = u(rng);
        break;
      }
      case 1: {  // many ties, zeros among them
        std::uniform_int_distribution<int> u(0, 5);
        for (float& v : values) v = static_cast<float>(u(rng));
        break;
      }
      case 2: {  // heavy tail: most values in the first bin
        std::exponential_distribution<float> e(0.05f);
        for (float& v : values) v = e(rng) * e(rng);
        break;
      }
      default: {  // one outlier far above a tight cluster
        std::uniform_real_distribution<float> u(10.0f, 10.001f);
        for (float& v : values) v = u(rng);
        values[0] = 1e6f;
      }
    }
    EXPECT_EQ(MedianOfNonNegative(values, &scratch), NthElementMedian(values)) << "trial " << trial;
  }
  EXPECT_EQ(MedianOfNonNegative({0.0f, 0.0f, 0.0f}, &scratch), 0.0f);
  EXPECT_EQ(MedianOfNonNegative({7.0f}, &scratch), 7.0f);
  EXPECT_EQ(MedianOfNonNegative({1.0f, 2.0f}, &scratch), 2.0f);  // rank size / 2
}

}  // namespace
}  // namespace pdlvo
