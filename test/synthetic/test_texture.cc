#include "synthetic/texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace pdlvo::synthetic {
namespace {

constexpr int kNumKinds = static_cast<int>(TextureKind::kCeiling) + 1;

Material MakeMaterial(int kind, uint32_t seed, float albedo = 0.5f, float contrast = 1.0f) {
  Material m;
  m.texture = static_cast<TextureKind>(kind);
  m.seed = seed;
  m.albedo = albedo;
  m.contrast = contrast;
  return m;
}

// Where a texture is meant to be used: walls start at the ground (v = height)
// and have a typical extent; ground textures can be anywhere.
struct Domain {
  double v_min, v_max;
};
Domain DomainOf(int kind) {
  switch (static_cast<TextureKind>(kind)) {
    case TextureKind::kBrick:
    case TextureKind::kConcrete:
    case TextureKind::kWindowFacade:
    case TextureKind::kSign:
    case TextureKind::kBark:
    case TextureKind::kFoliage:
    case TextureKind::kMetal:
    case TextureKind::kBlank:
      return {0.0, 12.0};
    case TextureKind::kDoor:
      return {0.0, 2.5};
    case TextureKind::kCarBody:
      return {0.0, 1.5};
    case TextureKind::kIndoorWall:
      return {0.0, 3.0};
    default:
      return {-300.0, 300.0};
  }
}

Eigen::Vector2d RandomUv(int kind, std::mt19937* rng) {
  const Domain d = DomainOf(kind);
  std::uniform_real_distribution<double> u(-300.0, 300.0), v(d.v_min, d.v_max);
  return {u(*rng), v(*rng)};
}

struct Stats {
  double mean = 0.0, std = 0.0;
};
Stats Measure(const std::vector<double>& x) {
  Stats s;
  for (const double xi : x) s.mean += xi;
  s.mean /= x.size();
  for (const double xi : x) s.std += (xi - s.mean) * (xi - s.mean);
  s.std = std::sqrt(s.std / x.size());
  return s;
}

// Standard deviation over random points of the whole domain.
double StdOverDomain(const Material& m, double footprint, int n = 20000) {
  std::mt19937 rng(11);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(Albedo(m, RandomUv(static_cast<int>(m.texture), &rng), footprint));
  return Measure(x).std;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const Stats sa = Measure(a), sb = Measure(b);
  double cov = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) cov += (a[i] - sa.mean) * (b[i] - sb.mean);
  return cov / a.size() / (sa.std * sb.std);
}

TEST(Texture, DeterministicAndSeedDependent) {
  for (int kind = 0; kind < kNumKinds; ++kind) {
    SCOPED_TRACE(kind);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> fp(0.0, 0.05);
    int differ = 0;
    double abs_diff = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d uv = RandomUv(kind, &rng);
      const double f = fp(rng);
      const double a = Albedo(MakeMaterial(kind, 7), uv, f);
      const double b = Albedo(MakeMaterial(kind, 7), uv, f);
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0);
      const double c = Albedo(MakeMaterial(kind, 8), uv, f);
      differ += a != c;
      abs_diff += std::fabs(a - c) / n;
    }
    EXPECT_GT(differ, 0.95 * n);
    // The blank wall is allowed to be nearly the same for every seed.
    if (static_cast<TextureKind>(kind) != TextureKind::kBlank) {
      EXPECT_GT(abs_diff, 0.02);
    }
  }
}

TEST(Texture, RangeIsUnitInterval) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> uv(-1000.0, 1000.0);
  const double footprints[] = {0.0, -1.0, 1e-4, 0.003, 0.02, 0.1, 1.0, 10.0, std::nan("")};
  for (int kind = 0; kind < kNumKinds; ++kind) {
    SCOPED_TRACE(kind);
    for (const float albedo : {0.0f, 0.05f, 0.5f, 0.95f, 1.0f}) {
      for (const float contrast : {0.0f, 1.0f, 4.0f}) {
        for (int i = 0; i < 300; ++i) {
          const Material m = MakeMaterial(kind, i, albedo, contrast);
          const double a = Albedo(m, {uv(rng), uv(rng)}, footprints[i % 9]);
          ASSERT_TRUE(a >= 0.0 && a <= 1.0) << a;
        }
      }
    }
  }
}

TEST(Texture, MeanIsAlbedo) {
  for (int kind = 0; kind < kNumKinds; ++kind) {
    for (const float albedo : {0.25f, 0.5f, 0.75f}) {
      for (const double footprint : {0.0, 0.01, 0.3}) {
        for (uint32_t seed = 0; seed < 3; ++seed) {
          SCOPED_TRACE(testing::Message() << "kind " << kind << " albedo " << albedo << " footprint " << footprint
                                          << " seed " << seed);
          std::mt19937 rng(3 + seed);
          std::vector<double> x;
          const Material m = MakeMaterial(kind, seed, albedo);
          for (int i = 0; i < 20000; ++i) x.push_back(Albedo(m, RandomUv(kind, &rng), footprint));
          EXPECT_NEAR(Measure(x).mean, albedo, albedo == 0.5f ? 0.05 : 0.1);
        }
      }
    }
  }
}

// Detail under the footprint is removed: the energy of a fixed 5 mm
// difference (a high-pass at the scale of a near pixel) drops by an order of
// magnitude between a 5 mm and a 0.2 m footprint.
TEST(Texture, HighPassFadesWithFootprint) {
  auto high_pass = [](int kind, double footprint) {
    double sum = 0.0;
    for (uint32_t seed = 0; seed < 4; ++seed) {
      std::mt19937 rng(4);
      const Material m = MakeMaterial(kind, seed);
      for (int i = 0; i < 10000; ++i) {
        const Eigen::Vector2d uv = RandomUv(kind, &rng);
        const double a = Albedo(m, uv, footprint);
        const double du = Albedo(m, uv + Eigen::Vector2d(0.005, 0.0), footprint) - a;
        const double dv = Albedo(m, uv + Eigen::Vector2d(0.0, 0.005), footprint) - a;
        sum += du * du + dv * dv;
      }
    }
    return sum;
  };
  for (int kind = 0; kind < kNumKinds; ++kind) {
    SCOPED_TRACE(kind);
    const double fine = high_pass(kind, 0.005), coarse = high_pass(kind, 0.2);
    EXPECT_GT(fine, 0.0);
    EXPECT_LT(coarse, 0.1 * fine);
  }
}

// Band-limited relative to the footprint itself: at 5 cm, differences over a
// quarter footprint are small next to differences over two footprints
// (unfiltered detail would make them comparable).
TEST(Texture, NoDetailBelowFootprint) {
  const double footprint = 0.05;
  for (int kind = 0; kind < kNumKinds; ++kind) {
    SCOPED_TRACE(kind);
    double small = 0.0, large = 0.0;
    for (uint32_t seed = 0; seed < 4; ++seed) {
      std::mt19937 rng(5);
      const Material m = MakeMaterial(kind, seed);
      for (int i = 0; i < 10000; ++i) {
        const Eigen::Vector2d uv = RandomUv(kind, &rng);
        const double a = Albedo(m, uv, footprint);
        const double ds = Albedo(m, uv + Eigen::Vector2d(0.25 * footprint, 0.0), footprint) - a;
        const double dl = Albedo(m, uv + Eigen::Vector2d(2.0 * footprint, 0.0), footprint) - a;
        small += ds * ds;
        large += dl * dl;
      }
    }
    EXPECT_LT(small, 0.15 * large);
  }
}

// At a 1 m footprint a few metres of surface are nearly uniform.
TEST(Texture, NearlyUniformAtLargeFootprint) {
  for (int kind = 0; kind < kNumKinds; ++kind) {
    SCOPED_TRACE(kind);
    std::mt19937 rng(6);
    double std_sum = 0.0;
    const int windows = 20;
    for (int w = 0; w < windows; ++w) {
      const Material m = MakeMaterial(kind, w);
      const Domain d = DomainOf(kind);
      const Eigen::Vector2d corner = RandomUv(kind, &rng);
      const double v0 = std::min(corner.y(), d.v_max - 3.0);
      std::vector<double> x;
      for (int i = 0; i < 30; ++i) {
        for (int j = 0; j < 30; ++j) {
          x.push_back(Albedo(m, {corner.x() + 0.1 * i, std::max(d.v_min, v0 + 0.1 * j)}, 1.0));
        }
      }
      std_sum += Measure(x).std;
    }
    EXPECT_LT(std_sum / windows, 0.03);
  }
}

TEST(Texture, BlankHasMuchLowerContrast) {
  for (uint32_t seed = 0; seed < 3; ++seed) {
    const double blank = StdOverDomain(MakeMaterial(static_cast<int>(TextureKind::kBlank), seed), 0.005);
    const double brick = StdOverDomain(MakeMaterial(static_cast<int>(TextureKind::kBrick), seed), 0.005);
    const double facade = StdOverDomain(MakeMaterial(static_cast<int>(TextureKind::kWindowFacade), seed), 0.005);
    EXPECT_GT(blank, 0.0);
    EXPECT_LT(blank, 0.1 * brick);
    EXPECT_LT(blank, 0.1 * facade);
  }
}

TEST(Texture, ContrastScalesVariation) {
  const Material low = MakeMaterial(static_cast<int>(TextureKind::kConcrete), 1, 0.5f, 0.5f);
  const Material high = MakeMaterial(static_cast<int>(TextureKind::kConcrete), 1, 0.5f, 1.0f);
  EXPECT_NEAR(StdOverDomain(low, 0.005) / StdOverDomain(high, 0.005), 0.5, 0.05);
}

// Cell textures do not repeat: over the range of periods a surface can draw
// (cell sizes vary with the seed), the correlation of the texture with itself
// shifted by that period stays clearly below 1 at full detail. A strictly
// periodic texture would reach ~1 at its period.
TEST(Texture, NoTiling) {
  struct Case {
    TextureKind kind;
    double min_period, max_period, step;
  };
  const Case cases[] = {{TextureKind::kBrick, 0.19, 0.26, 0.0025},
                        {TextureKind::kFloorTile, 0.29, 0.61, 0.005},
                        {TextureKind::kWindowFacade, 1.55, 2.65, 0.01}};
  for (const Case& c : cases) {
    for (uint32_t seed = 0; seed < 3; ++seed) {
      SCOPED_TRACE(testing::Message() << "kind " << static_cast<int>(c.kind) << " seed " << seed);
      const Material m = MakeMaterial(static_cast<int>(c.kind), seed);
      std::mt19937 rng(7);
      std::vector<Eigen::Vector2d> uvs;
      for (int i = 0; i < 3000; ++i) uvs.push_back(RandomUv(static_cast<int>(c.kind), &rng));
      std::vector<double> base;
      for (const auto& uv : uvs) base.push_back(Albedo(m, uv, 0.0));
      double best = -1.0;
      for (double p = c.min_period; p <= c.max_period; p += c.step) {
        std::vector<double> shifted;
        for (const auto& uv : uvs) shifted.push_back(Albedo(m, uv + Eigen::Vector2d(p, 0.0), 0.0));
        best = std::max(best, Correlation(base, shifted));
      }
      EXPECT_LT(best, 0.75);
    }
  }
}

}  // namespace
}  // namespace pdlvo::synthetic
