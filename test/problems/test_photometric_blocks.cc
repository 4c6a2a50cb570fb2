#include "problems/photometric_blocks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "problems/tracking_problem.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

// A block of pair `pair` whose target is gain * host + offset.
PhotometricBlock<8> BlockWithBrightness(std::mt19937& rng, int pair, double gain, double offset) {
  std::uniform_real_distribution<double> intensity(20.0, 110.0);
  PhotometricBlock<8> b;
  b.pair = pair;
  for (int m = 0; m < 8; ++m) {
    b.obs.host_intensities[m] = intensity(rng);
    b.target_values[m] = gain * b.obs.host_intensities[m] + offset;
  }
  return b;
}

// DSO's gradient weight from the host image: on a ramp of slope g every
// pattern pixel's weight is sqrt(c^2 / (c^2 + g^2)); on a flat image, or with
// c = 0, it is 1. The weights do not change the host intensities.
TEST(PhotometricBlocks, HostWeightsFollowTheHostGradient) {
  const int width = 64, height = 48;
  const auto ramp = [&](double gu, double gv) {
    ImageF image(height, width);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) image(v, u) = static_cast<float>(20.0 + gu * u + gv * v);
    return image;
  };
  const ImageF steep = ramp(3.0, 4.0), flat = ramp(0.0, 0.0);
  CameraView view;
  view.available = true;
  view.intrinsics = view.intrinsics0 = PinholeCamera{width, height, 50.0, 50.0, 31.5, 23.5};
  const Eigen::Vector2d pixel(20.25, 30.5);
  for (const double c : {0.0, 5.0, 50.0}) {
    view.image = ImageSampler(steep);
    HostSample<8> weighted, unweighted;
    ASSERT_TRUE(SampleHost(view, 0, pixel, 4.0, 0, c, &weighted));
    ASSERT_TRUE(SampleHost(view, 0, pixel, 4.0, 0, 0.0, &unweighted));
    const double expected = c > 0.0 ? std::sqrt(c * c / (c * c + 25.0)) : 1.0;  // |g| = 5
    for (int m = 0; m < 8; ++m) {
      EXPECT_NEAR(weighted.weights[m], expected, 1e-6) << "c " << c << " pixel " << m;
      EXPECT_EQ(unweighted.weights[m], 1.0);
      EXPECT_EQ(weighted.intensities[m], unweighted.intensities[m]);
    }
    view.image = ImageSampler(flat);
    ASSERT_TRUE(SampleHost(view, 0, pixel, 4.0, 0, c, &weighted));
    for (int m = 0; m < 8; ++m) EXPECT_EQ(weighted.weights[m], 1.0);
  }
}

// The brightness is estimated before outliers are judged: a pair whose
// camera doubled its gain keeps all its blocks, and only the block that fits
// no brightness leaves.
TEST(PhotometricBlocks, OutliersAreJudgedUnderTheNewBrightness) {
  std::mt19937 rng(5);
  std::vector<PhotometricBlock<8>> blocks;
  for (int i = 0; i < 40; ++i) blocks.push_back(BlockWithBrightness(rng, 0, 2.0, 10.0));
  for (int i = 0; i < 40; ++i) blocks.push_back(BlockWithBrightness(rng, 1, 1.0, 0.0));
  PhotometricBlock<8> outlier = BlockWithBrightness(rng, 1, 1.0, 0.0);
  for (int m = 0; m < 8; ++m) outlier.target_values[m] = m % 2 ? 250.0 : 0.0;
  blocks.push_back(outlier);
  // Under the brightness (1, 0) the first pair's blocks are off by 30-120.
  BlockSelectionOptions options;
  options.adaptive_outliers = false;
  std::vector<Brightness> brightness(2);
  std::vector<PhotometricBlock<8>> estimated = blocks;
  FinishSelection(options, true, &estimated, &brightness);
  EXPECT_EQ(estimated.size(), 80u);
  EXPECT_NEAR(brightness[0].a, 2.0, 1e-6);
  EXPECT_NEAR(brightness[0].b, 10.0, 1e-4);
  EXPECT_NEAR(brightness[1].a, 1.0, 0.05);
  for (const PhotometricBlock<8>& b : estimated) {
    EXPECT_EQ(b.obs.a, brightness[b.pair].a);
    EXPECT_LT(b.rms, 5.0);
  }

  // Fixed brightness: (1, 0) for every pair, so the gained pair is all outliers.
  options.brightness = BrightnessMode::kFixed;
  brightness.assign(2, Brightness{2.0, 10.0});
  std::vector<PhotometricBlock<8>> fixed = blocks;
  FinishSelection(options, true, &fixed, &brightness);
  EXPECT_EQ(fixed.size(), 40u);
  EXPECT_EQ(brightness[0].a, 1.0);
  EXPECT_EQ(brightness[0].b, 0.0);
  for (const PhotometricBlock<8>& b : fixed) EXPECT_EQ(b.pair, 1);
}

// The brightness starts from the estimate it is given: with `estimate`
// false it is used as it is.
TEST(PhotometricBlocks, HeldBrightnessIsUsedAsGiven) {
  std::mt19937 rng(6);
  std::vector<PhotometricBlock<8>> blocks;
  for (int i = 0; i < 20; ++i) blocks.push_back(BlockWithBrightness(rng, 0, 1.5, 4.0));
  BlockSelectionOptions options;
  std::vector<Brightness> brightness = {Brightness{1.5, 4.0}};
  FinishSelection(options, false, &blocks, &brightness);
  EXPECT_EQ(blocks.size(), 20u);
  EXPECT_EQ(brightness[0].a, 1.5);
  EXPECT_EQ(brightness[0].b, 4.0);
  for (const PhotometricBlock<8>& b : blocks) EXPECT_NEAR(b.rms, 0.0, 1e-9);
}

// A rendered campus_day piece with a region of every camera's images that is
// either masked or covered by something that moves with the rig.
struct MaskedScene {
  MaskedScene() {
    synthetic::SynthesisOptions options;
    options.frames = 4;
    options.scale = 0.5;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"),
                                  dir.File("seq"), options);
    reader = std::make_unique<SequenceReader>(dir.File("seq"));
    keyframe = reader->ReadFrame(0);
    current = reader->ReadFrame(3);
    plain_rig = reader->rig();
    masked_rig = plain_rig;
    for (RigCamera& cam : masked_rig.cameras) {
      cam.mask = cv::Mat(cam.intrinsics.height, cam.intrinsics.width, CV_8UC1, cv::Scalar(255));
      cam.mask.rowRange(Region(cam), cam.intrinsics.height).setTo(0);
    }
    const auto& gt = *reader->ground_truth();
    truth = gt[3].T_w_b.inverse() * gt[0].T_w_b;
  }
  // The region: the lowest 40% of the rows, where a car's body would be.
  static int Region(const RigCamera& cam) { return cam.intrinsics.height * 3 / 5; }

  // The frame's images with the region replaced: by noise (seeded), or by a
  // texture that is the same in every frame (seed < 0).
  std::vector<ImageF> Covered(const Frame& frame, int seed) const {
    std::mt19937 rng(seed < 0 ? 1u : static_cast<unsigned>(seed));
    std::uniform_real_distribution<float> noise(0.0f, 240.0f);
    std::vector<ImageF> images;
    for (int c = 0; c < plain_rig.num_cameras(); ++c) {
      ImageF image = frame.images[c].clone();
      for (int v = Region(plain_rig.cameras[c]); v < image.rows; ++v)
        for (int u = 0; u < image.cols; ++u)
          image(v, u) = seed < 0 ? static_cast<float>(120.0 + 60.0 * std::sin(0.4 * u) * std::cos(0.3 * v))
                                 : noise(rng);
      images.push_back(image);
    }
    return images;
  }

  TrackingResult Track(const Rig& rig, const std::vector<ImageF>& keyframe_images,
                       const std::vector<ImageF>& current_images, std::vector<DepthPoint>* points = nullptr) const {
    const std::vector<DepthPoint> selected =
        SelectPoints(keyframe_images, rig, ProjectScan(keyframe.scan, rig, {}), {});
    if (points != nullptr) *points = selected;
    Tracker tracker(rig, TrackingOptions());
    tracker.SetKeyframe(BuildPyramids(keyframe_images, {}), selected);
    return tracker.Track(BuildPyramids(current_images, {}), Eigen::Isometry3d::Identity());
  }

  double Error(const TrackingResult& r) const { return (truth.inverse() * r.T_cur_kf).translation().norm(); }

  testing::TempDir dir;
  std::unique_ptr<SequenceReader> reader;
  Frame keyframe, current;
  Rig plain_rig, masked_rig;
  Eigen::Isometry3d truth;
};

TEST(PhotometricBlocks, AMaskedRegionChangesNothingAndAnUnmaskedOneSpoilsTracking) {
  const MaskedScene s;
  std::vector<DepthPoint> clean_points, noisy_points;
  const TrackingResult clean = s.Track(s.masked_rig, s.keyframe.images, s.current.images, &clean_points);
  const TrackingResult noisy = s.Track(s.masked_rig, s.Covered(s.keyframe, 1), s.Covered(s.current, 2), &noisy_points);
  // Point selection and every level of tracking never read a masked pixel.
  ASSERT_EQ(clean_points.size(), noisy_points.size());
  for (std::size_t i = 0; i < clean_points.size(); ++i) EXPECT_EQ(clean_points[i].pixel, noisy_points[i].pixel);
  ASSERT_TRUE(clean.success) << clean.failure;
  EXPECT_TRUE(noisy.success) << noisy.failure;
  EXPECT_EQ(PoseToVector(clean.T_cur_kf), PoseToVector(noisy.T_cur_kf));
  EXPECT_EQ(clean.residuals, noisy.residuals);

  // The same region covered by what moves with the rig (the same texture in
  // both frames) and left unmasked pulls the estimate towards no motion.
  const TrackingResult unmasked = s.Track(s.plain_rig, s.Covered(s.keyframe, -1), s.Covered(s.current, -1));
  const TrackingResult masked = s.Track(s.masked_rig, s.Covered(s.keyframe, -1), s.Covered(s.current, -1));
  std::printf("motion %.3f m; error masked %.4f m (clean %.4f m), unmasked %.4f m (%s)\n",
              s.truth.translation().norm(), s.Error(masked), s.Error(clean), s.Error(unmasked),
              unmasked.success ? "success" : unmasked.failure.c_str());
  EXPECT_EQ(PoseToVector(masked.T_cur_kf), PoseToVector(clean.T_cur_kf));
  EXPECT_LT(s.Error(clean), 0.02);
  EXPECT_GT(s.Error(unmasked), 5.0 * std::max(s.Error(clean), 0.005));
}

}  // namespace
}  // namespace pdlvo
