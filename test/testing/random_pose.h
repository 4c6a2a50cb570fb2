#pragma once
// Seeded random states for tests.
#include <random>

#include "geometry/se3.h"

namespace pdlvo::testing {

inline Eigen::Vector3d RandomVector3(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}

inline Eigen::Quaterniond RandomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

inline Eigen::Isometry3d RandomPose(std::mt19937& rng, double translation_scale = 1.0) {
  return MakeIsometry(RandomQuaternion(rng), RandomVector3(rng, translation_scale));
}

}  // namespace pdlvo::testing
