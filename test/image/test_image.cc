#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "camera/pinhole_camera.h"
#include "common/errors.h"
#include "image/image.h"
#include "image/image_pyramid.h"
#include "image/image_sampler.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

// An image sampled from f at the pixel centres.
template <typename F>
ImageF MakeImage(int w, int h, F f) {
  ImageF img(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img(y, x) = static_cast<float>(f(x, y));
  return img;
}

TEST(ImageSampler, ReproducesABilinearFunctionExactly) {
  // f = a + b u + c v + d u v is its own bilinear interpolant.
  auto f = [](double u, double v) { return 10.0 + 0.5 * u - 0.25 * v + 0.01 * u * v; };
  const ImageF img = MakeImage(40, 30, f);
  const ImageSampler sampler(img);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0, 39), V(0, 29);
  for (int i = 0; i < 200; ++i) {
    const double u = U(rng), v = V(rng);
    double value, du, dv;
    sampler.Evaluate(u, v, &value, &du, &dv);
    EXPECT_NEAR(value, f(u, v), 1e-4);  // float storage
    EXPECT_NEAR(du, 0.5 + 0.01 * v, 1e-5);
    EXPECT_NEAR(dv, -0.25 + 0.01 * u, 1e-5);
  }
  // The corners of the domain are reachable, including the last row and column.
  EXPECT_NEAR(sampler(39.0, 29.0), f(39, 29), 1e-4);
  EXPECT_NEAR(sampler(0.0, 0.0), f(0, 0), 1e-4);
  EXPECT_TRUE(sampler.InBounds(39.0, 29.0));
  EXPECT_FALSE(sampler.InBounds(39.01, 29.0));
  EXPECT_FALSE(sampler.InBounds(-0.01, 3.0));
}

TEST(ImageSampler, DerivativeIsThatOfTheInterpolant) {
  // On a smooth image, the derivative equals a numeric derivative of the
  // sampled values inside a cell (where the interpolant is smooth).
  const ImageF img = MakeImage(64, 64, [](double u, double v) {
    return 128.0 + 60.0 * std::sin(0.21 * u) * std::cos(0.17 * v);
  });
  const ImageSampler sampler(img);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> frac(0.1, 0.9);
  std::uniform_int_distribution<int> cell(0, 62);
  for (int i = 0; i < 200; ++i) {
    const double u = cell(rng) + frac(rng), v = cell(rng) + frac(rng);
    double value, du, dv;
    sampler.Evaluate(u, v, &value, &du, &dv);
    const double h = 1e-5;
    EXPECT_NEAR(du, (sampler(u + h, v) - sampler(u - h, v)) / (2 * h), 1e-6);
    EXPECT_NEAR(dv, (sampler(u, v + h) - sampler(u, v - h)) / (2 * h), 1e-6);
    // And the interpolant is close to the true function (|f''| <= 60*0.21^2).
    EXPECT_NEAR(value, 128.0 + 60.0 * std::sin(0.21 * u) * std::cos(0.17 * v), 60 * 0.05 / 8 * 2 + 1e-3);
  }
}

TEST(ImageSampler, JetCarriesTheSameDerivative) {
  const ImageF img = MakeImage(32, 32, [](double u, double v) { return u * u + 3 * v; });
  const ImageSampler sampler(img);
  using Jet = ceres::Jet<double, 2>;
  const Jet u(7.3, 0), v(11.6, 1);
  const Jet r = sampler(u, v);
  double value, du, dv;
  sampler.Evaluate(7.3, 11.6, &value, &du, &dv);
  EXPECT_EQ(r.a, value);
  EXPECT_EQ(r.v[0], du);
  EXPECT_EQ(r.v[1], dv);
}

// Expects value, du, dv of N samples at (u, v) + offsets to be those of
// single Evaluate calls, within `tolerance` (0: exactly).
template <int N>
void ExpectSingleSamples(const ImageSampler& sampler, double u, double v, const Eigen::Matrix<double, 2, N>& offsets,
                         const double* value, const double* du, const double* dv, double tolerance) {
  for (int m = 0; m < N; ++m) {
    double value1, du1, dv1;
    sampler.Evaluate(u + offsets(0, m), v + offsets(1, m), &value1, &du1, &dv1);
    EXPECT_NEAR(value[m], value1, tolerance) << "sample " << m << " at " << u << " " << v;
    EXPECT_NEAR(du[m], du1, tolerance) << "sample " << m << " at " << u << " " << v;
    EXPECT_NEAR(dv[m], dv1, tolerance) << "sample " << m << " at " << u << " " << v;
  }
}

TEST(ImageSampler, ShiftedSamplesEqualSingleSamplesAndStopShortOfTheLastRowAndColumn) {
  const ImageF img = MakeImage(40, 30, [](double u, double v) { return 100.0 + 50.0 * std::sin(0.3 * u + 0.2 * v); });
  const ImageSampler sampler(img);
  const std::array<Eigen::Vector2i, 3> offsets = {Eigen::Vector2i(-2, 0), Eigen::Vector2i(1, -1),
                                                  Eigen::Vector2i(0, 2)};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(2, 38), V(1, 27);
  Eigen::Matrix<double, 2, 3> as_real;
  for (int m = 0; m < 3; ++m) as_real.col(m) = offsets[m].cast<double>();
  double value[3], du[3], dv[3];
  for (int i = 0; i < 200; ++i) {
    const double u = U(rng), v = V(rng);
    ASSERT_TRUE(sampler.EvaluateShifted<3>(u, v, offsets, value, du, dv)) << u << " " << v;
    ExpectSingleSamples(sampler, u, v, as_real, value, du, dv, 1e-9);
  }
  // Every sample must lie in [0, 39) x [0, 29): offset (1, -1) reaches u = 39
  // from u = 38, offset (0, 2) reaches v = 29 from v = 27.
  EXPECT_TRUE(sampler.EvaluateShifted<3>(37.99, 26.99, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateShifted<3>(38.0, 20.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateShifted<3>(20.0, 27.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateShifted<3>(1.99, 20.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateShifted<3>(20.0, 0.99, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateShifted<3>(std::nan(""), 20.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateShifted<3>(1e30, 20.0, offsets, value, du, dv));
}

TEST(ImageSampler, SamplesAtRealOffsetsEqualSingleSamplesBitForBitAndStopShortOfTheLastRowAndColumn) {
  const ImageF img = MakeImage(40, 30, [](double u, double v) { return 100.0 + 50.0 * std::sin(0.3 * u + 0.2 * v); });
  const ImageSampler sampler(img);
  Eigen::Matrix<double, 2, 3> offsets;
  offsets << -2.3, 1.4, 0.2,  //
      0.1, -1.2, 2.5;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(2.3, 37.6), V(1.2, 26.5);
  double value[3], du[3], dv[3];
  for (int i = 0; i < 200; ++i) {
    const double u = U(rng), v = V(rng);
    ASSERT_TRUE(sampler.EvaluateOffsets<3>(u, v, offsets, value, du, dv)) << u << " " << v;
    ExpectSingleSamples(sampler, u, v, offsets, value, du, dv, 0.0);  // bit for bit
  }
  // Every sample must lie in [0, 39) x [0, 29): offset (1.4, -1.2) reaches
  // u = 39 from u = 37.6, offset (0.2, 2.5) reaches v = 29 from v = 26.5,
  // offset (-2.3, 0.1) reaches u = 0 from u = 2.3.
  EXPECT_TRUE(sampler.EvaluateOffsets<3>(37.59, 26.49, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateOffsets<3>(37.6, 20.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateOffsets<3>(20.0, 26.5, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateOffsets<3>(2.29, 20.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateOffsets<3>(20.0, 1.19, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateOffsets<3>(std::nan(""), 20.0, offsets, value, du, dv));
  EXPECT_FALSE(sampler.EvaluateOffsets<3>(1e30, 20.0, offsets, value, du, dv));
}

TEST(ImagePyramid, AveragingFollowsThePixelCentreConvention) {
  // A horizontal ramp I = u: level k at pixel u_k holds the level-0 coordinate
  // of that pixel's centre, FromLevel(u_k, k).
  const ImageF img = MakeImage(64, 48, [](double u, double) { return u; });
  const ImagePyramid pyramid(img, 4);
  ASSERT_EQ(pyramid.num_levels(), 4);
  for (int k = 0; k < 4; ++k) {
    const ImageF& level = pyramid.level(k);
    EXPECT_EQ(level.cols, 64 >> k);
    EXPECT_EQ(level.rows, 48 >> k);
    for (int x = 0; x < level.cols; ++x) {
      EXPECT_NEAR(level(1, x), PinholeCamera::FromLevel(Eigen::Vector2d(x, 0), k).x(), 1e-5);
    }
  }
}

TEST(ImagePyramid, LevelCountFollowsImageSize) {
  const PyramidOptions options;  // 5 levels at most, shorter side >= 24
  EXPECT_EQ(NumPyramidLevels(616, 808, options), 5);
  EXPECT_EQ(NumPyramidLevels(1242, 375, options), 4);  // 375 >> 4 = 23 < 24
  EXPECT_EQ(NumPyramidLevels(40, 40, options), 1);
  EXPECT_EQ(NumPyramidLevels(10, 10, options), 1);
}

TEST(ImagePyramid, MaskLevelsAreConservative) {
  cv::Mat1b mask(8, 8, uint8_t(255));
  mask(0, 0) = 0;
  const auto levels = BuildMaskPyramid(mask, 3);
  EXPECT_EQ(levels[1](0, 0), 0);
  EXPECT_EQ(levels[1](0, 1), 255);
  EXPECT_EQ(levels[2](0, 0), 0);
  EXPECT_EQ(levels[2](1, 1), 255);
}

TEST(Image, GradientMagnitudeOfALinearImage) {
  const ImageF img = MakeImage(20, 10, [](double u, double v) { return 2 * u - 3 * v; });
  ImageF magnitude(img.rows, img.cols);
  ComputeGradientMagnitude(img, cv::Rect(0, 0, img.cols, img.rows), &magnitude);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) EXPECT_NEAR(magnitude(y, x), std::sqrt(13.0), 1e-5);
}

TEST(Image, GradientMagnitudeOfRegionsIsCentralDifferencesThereAndNothingElsewhere) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(0.0f, 255.0f);
  ImageF img(23, 31);
  for (auto& px : img) px = value(rng);
  // Central differences, one-sided at the border.
  const auto at = [&img](int y, int x) { return img(std::clamp(y, 0, img.rows - 1), std::clamp(x, 0, img.cols - 1)); };
  const auto gx = [&](int y, int x) { return (x == 0 || x == img.cols - 1 ? 1.0f : 0.5f) * (at(y, x + 1) - at(y, x - 1)); };
  const auto gy = [&](int y, int x) { return (y == 0 || y == img.rows - 1 ? 1.0f : 0.5f) * (at(y + 1, x) - at(y - 1, x)); };
  const float untouched = -1.0f;
  ImageF magnitude(img.rows, img.cols, untouched);
  // One region inside, one over the top-left corner, one past the bottom-right.
  const std::vector<cv::Rect> regions = {{5, 4, 9, 7}, {-3, -2, 6, 5}, {26, 19, 10, 10}};
  for (const cv::Rect& r : regions) ComputeGradientMagnitude(img, r, &magnitude);
  int written = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const bool in = std::any_of(regions.begin(), regions.end(), [&](const cv::Rect& r) { return r.contains({x, y}); });
      if (!in) {
        EXPECT_EQ(magnitude(y, x), untouched) << x << " " << y;
        continue;
      }
      ++written;
      const double dx = gx(y, x), dy = gy(y, x);  // float differences, squared in double
      EXPECT_EQ(magnitude(y, x), static_cast<float>(std::sqrt(dx * dx + dy * dy))) << x << " " << y;
    }
  }
  EXPECT_EQ(written, 9 * 7 + 3 * 3 + 5 * 4);
}

TEST(Image, PngRoundTripAndColourToGray) {
  testing::TempDir dir;
  const ImageF img = MakeImage(16, 8, [](double u, double v) { return 10 * u + v - 3.4; });
  WriteGrayImage(img, dir.File("a.png"));
  const ImageF back = ReadGrayImage(dir.File("a.png"));
  ASSERT_EQ(back.cols, 16);
  EXPECT_EQ(back(0, 0), 0.0f);               // saturated at 0
  EXPECT_EQ(back(2, 3), std::round(30 + 2 - 3.4f));  // rounded
  cv::Mat3b colour(4, 4, cv::Vec3b(100, 100, 100));
  cv::imwrite(dir.File("c.png"), colour);
  EXPECT_EQ(ReadGrayImage(dir.File("c.png"))(1, 1), 100.0f);
}

TEST(Image, AColourJpegReadsAsTheLumaItStores) {
  testing::TempDir dir;
  // Saturated colours, where the luma and a gray made of the decoded (and
  // clipped) colour part.
  cv::Mat3b colour(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) colour(y, x) = cv::Vec3b(static_cast<uint8_t>(8 * x), 255, static_cast<uint8_t>(255 - 8 * y));
  ASSERT_TRUE(cv::imwrite(dir.File("c.JPG"), colour));
  const cv::Mat1b luma = cv::imread(dir.File("c.JPG"), cv::IMREAD_GRAYSCALE);
  cv::Mat1b converted;
  cv::cvtColor(cv::imread(dir.File("c.JPG"), cv::IMREAD_COLOR), converted, cv::COLOR_BGR2GRAY);
  ASSERT_GT(cv::norm(luma, converted, cv::NORM_INF), 0.0) << "the test image must tell the two apart";
  const ImageF gray = ReadGrayImage(dir.File("c.JPG"));
  cv::Mat1f expected;
  luma.convertTo(expected, CV_32F);
  EXPECT_EQ(cv::norm(gray, expected, cv::NORM_INF), 0.0);
}

TEST(Image, BadImageFilesRaiseErrorsNamingTheFile) {
  testing::TempDir dir;
  auto message_of = [](const std::string& path) {
    try {
      ReadGrayImage(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of(dir.File("missing.png")).find("missing.png: image file does not exist"), std::string::npos);
  dir.Write("garbage.png", "this is not a png");
  EXPECT_NE(message_of(dir.File("garbage.png")).find("garbage.png: cannot decode"), std::string::npos);
  // A truncated PNG: the first 60 bytes of a valid one.
  const ImageF img = MakeImage(64, 64, [](double u, double v) { return u + v; });
  WriteGrayImage(img, dir.File("full.png"));
  std::ifstream in(dir.File("full.png"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  dir.Write("truncated.png", bytes.substr(0, 60));
  EXPECT_NE(message_of(dir.File("truncated.png")).find("truncated.png: cannot decode"), std::string::npos);
  cv::imwrite(dir.File("deep.png"), cv::Mat1w(4, 4, uint16_t(1000)));
  EXPECT_NE(message_of(dir.File("deep.png")).find("8-bit"), std::string::npos);
}

}  // namespace
}  // namespace pdlvo
