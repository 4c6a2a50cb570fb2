#include "odometry/trajectory_plot.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

#include "common/errors.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

// A loop of 8 m radius; the estimate drifts away from the truth.
void Loop(Trajectory* truth, Trajectory* estimate) {
  for (int i = 0; i < 120; ++i) {
    const double angle = 2.0 * M_PI * i / 120.0;
    StampedPose pose;
    pose.t = 0.1 * i;
    pose.T_w_b.translation() = 8.0 * Eigen::Vector3d(std::sin(angle), 1.0 - std::cos(angle), 0.0);
    truth->push_back(pose);
    pose.T_w_b.translation() += Eigen::Vector3d(0.0, 0.004 * i, 0.0);
    estimate->push_back(pose);
  }
}

int NonWhitePixels(const cv::Mat3b& image, const cv::Rect& region) {
  int count = 0;
  for (int y = region.y; y < region.y + region.height; ++y)
    for (int x = region.x; x < region.x + region.width; ++x) count += image(y, x) != cv::Vec3b(255, 255, 255);
  return count;
}

// Pixels of the error scale's two ends (viridis: dark violet and yellow).
int PixelsNear(const cv::Mat3b& image, const cv::Vec3b& colour) {
  int count = 0;
  for (const cv::Vec3b& p : cv::Mat_<cv::Vec3b>(image)) count += cv::norm(p, colour, cv::NORM_L1) < 40;
  return count;
}

TEST(TrajectoryPlot, WritesAPngOfTheTrajectoryColouredByItsError) {
  Trajectory truth, estimate;
  Loop(&truth, &estimate);
  const auto ate = EvaluateAte(truth, estimate);
  ASSERT_TRUE(ate.has_value());
  testing::TempDir dir;
  TrajectoryPlotOptions options;
  options.width = 900;
  options.height = 700;
  WriteTrajectoryPlot(estimate, &*ate, dir.File("t.png"), options);
  const cv::Mat image = cv::imread(dir.File("t.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 900);
  EXPECT_EQ(image.rows, 700);
  const cv::Mat3b plot = image;
  const cv::Rect whole(0, 0, plot.cols, plot.rows);
  EXPECT_GT(NonWhitePixels(plot, whole), 5000);
  EXPECT_LT(NonWhitePixels(plot, whole), plot.total() / 2);
  // Both ends of the error scale appear: the colour bar and the trajectory.
  EXPECT_GT(PixelsNear(plot, cv::Vec3b(84, 1, 68)), 100);
  EXPECT_GT(PixelsNear(plot, cv::Vec3b(36, 231, 253)), 100);
  // The drawing fills the plot: something in each quarter of it.
  const cv::Rect area(80, 76, 900 - 80 - 140, 700 - 76 - 56);
  for (int q = 0; q < 4; ++q) {
    const cv::Rect quarter(area.x + (q % 2) * area.width / 2, area.y + (q / 2) * area.height / 2, area.width / 2,
                           area.height / 2);
    EXPECT_GT(NonWhitePixels(plot, quarter), 500) << q;
  }
}

TEST(TrajectoryPlot, WithoutGroundTruthDrawsTheEstimateAlone) {
  Trajectory truth, estimate;
  Loop(&truth, &estimate);
  const cv::Mat3b plain = DrawTrajectoryTopView(estimate, nullptr);
  const auto ate = EvaluateAte(truth, estimate);
  ASSERT_TRUE(ate.has_value());
  const cv::Mat3b compared = DrawTrajectoryTopView(estimate, &*ate);
  EXPECT_EQ(plain.cols, TrajectoryPlotOptions().width);
  EXPECT_EQ(plain.rows, TrajectoryPlotOptions().height);
  EXPECT_GT(NonWhitePixels(plain, cv::Rect(0, 0, plain.cols, plain.rows)), 5000);
  // No colour bar (right margin) and no error colours without ground truth.
  const cv::Rect bar(plain.cols - 140 + 20, 76, 30, plain.rows - 76 - 56);
  EXPECT_EQ(NonWhitePixels(plain, bar), 0);
  EXPECT_GT(NonWhitePixels(compared, bar), 1000);
  EXPECT_EQ(PixelsNear(plain, cv::Vec3b(36, 231, 253)), 0);
}

TEST(TrajectoryPlot, UnwritablePathIsAnInputError) {
  Trajectory truth, estimate;
  Loop(&truth, &estimate);
  EXPECT_THROW(WriteTrajectoryPlot(estimate, nullptr, "/nonexistent/dir/t.png"), InputError);
}

}  // namespace
}  // namespace pdlvo
