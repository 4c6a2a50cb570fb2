#include "odometry/keyframe_map.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "image/image_sampler.h"
#include "io/sequence.h"
#include "lidar/lidar_scan_io.h"
#include "odometry/frontend/depth_evaluation.h"
#include "odometry/odometry.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

// campus_day, 10 frames at half size with ground-truth depth, and the
// odometry's keyframes over them.
struct MappedRun {
  MappedRun() {
    synthetic::SynthesisOptions options;
    options.frames = 10;
    options.scale = 0.5;
    options.write_depth = true;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml"),
                                  dir.File("seq"), options);
    reader = std::make_unique<SequenceReader>(dir.File("seq"));
    // A window of 2 so that 10 frames see keyframes leave it.
    OdometryOptions odometry_options;
    odometry_options.window_size = kWindow;
    Odometry odometry(reader->rig(), odometry_options);
    for (int i = 0; i < reader->num_frames(); ++i) {
      made += odometry.Process(reader->ReadFrame(i)).keyframe;
      for (Keyframe& k : odometry.TakeFinishedKeyframes()) keyframes.push_back(std::move(k));
      most_held = std::max(most_held, odometry.Keyframes().size());
    }
    for (const Keyframe& k : odometry.Keyframes()) keyframes.push_back(k);
    std::sort(keyframes.begin(), keyframes.end(), [](const Keyframe& a, const Keyframe& b) { return a.index < b.index; });
  }
  // The rendered depth (mm) of every camera.
  std::vector<cv::Mat> Depths(int frame) const {
    char name[32];
    std::snprintf(name, sizeof name, "/%06d.png", frame);
    std::vector<cv::Mat> depths;
    for (int c = 0; c < reader->rig().num_cameras(); ++c)
      depths.push_back(cv::imread(dir.File("seq/depth/cam" + std::to_string(c)) + name, cv::IMREAD_UNCHANGED));
    return depths;
  }
  testing::TempDir dir;
  std::unique_ptr<SequenceReader> reader;
  static constexpr int kWindow = 2;
  std::vector<Keyframe> keyframes;  // taken as they finished, then the rest; in time order
  int made = 0;                      // frames that became keyframes
  std::size_t most_held = 0;         // the most keyframes the odometry held after a frame
};

const MappedRun& Campus() {
  static const MappedRun run;
  return run;
}

Eigen::Isometry3d GroundTruthPose(const MappedRun& run, double t) {
  for (const StampedPose& pose : *run.reader->ground_truth())
    if (std::abs(pose.t - t) < 1e-6) return pose.T_w_b;
  ADD_FAILURE() << "no ground truth at " << t;
  return Eigen::Isometry3d::Identity();
}

struct View {
  int camera;
  Eigen::Vector2d pixel;
  double depth_error;  // relative, against the rendered depth
};

// Every camera where p_b (body frame) projects onto a rendered surface.
std::vector<View> Views(const MappedRun& run, const Eigen::Vector3d& p_b, const std::vector<cv::Mat>& depths) {
  std::vector<View> views;
  for (int c = 0; c < run.reader->rig().num_cameras(); ++c) {
    const RigCamera& cam = run.reader->rig().cameras[c];
    const Eigen::Vector3d p_c = cam.T_cam_body * p_b;
    if (p_c.z() <= 0.0) continue;
    const Eigen::Vector2d uv = cam.intrinsics.Project(p_c);
    if (!cam.intrinsics.IsInside(uv, 1.0)) continue;
    const double truth = GroundTruthDepthAt(depths[c], uv);
    if (truth > 0.0) views.push_back({c, uv, std::abs(p_c.z() - truth) / truth});
  }
  return views;
}

TEST(KeyframeMap, TheOdometryHoldsOnlyTheWindowWhenFinishedKeyframesAreTaken) {
  const MappedRun& run = Campus();
  EXPECT_EQ(run.keyframes.size(), static_cast<std::size_t>(run.made));  // none lost, none twice
  for (std::size_t k = 1; k < run.keyframes.size(); ++k) EXPECT_LT(run.keyframes[k - 1].index, run.keyframes[k].index);
  EXPECT_LE(run.most_held, static_cast<std::size_t>(MappedRun::kWindow));
  // 10 frames make more keyframes than the window holds, or this proves nothing.
  EXPECT_GT(run.made, MappedRun::kWindow);
}

TEST(KeyframeMap, IsReadBackWithEveryPoint) {
  const MappedRun& run = Campus();
  ASSERT_GE(run.keyframes.size(), 2u);
  std::size_t total = 0;
  for (const Keyframe& k : run.keyframes) total += k.points.size();
  ASSERT_GT(total, 500u);
  testing::TempDir out;
  EXPECT_EQ(WriteKeyframeMap(run.keyframes, out.File("map.pcd")), total);
  EXPECT_FALSE(std::filesystem::exists(out.File("map.pcd.part")));
  const LidarScan ours = ReadPcdScan(out.File("map.pcd"));
  ASSERT_EQ(ours.size(), total);
  pcl::PointCloud<pcl::PointXYZI> theirs;
  ASSERT_EQ(pcl::io::loadPCDFile(out.File("map.pcd"), theirs), 0);
  ASSERT_EQ(theirs.size(), total);
  // Keyframe after keyframe, each point at T_w_b * p_b.
  std::size_t i = 0;
  for (const Keyframe& k : run.keyframes) {
    for (const KeyframePoint& p : k.points) {
      const Eigen::Vector3f expected = (k.T_w_b * p.p_b.cast<double>()).cast<float>();
      EXPECT_LT((ours.points[i].getVector3fMap() - expected).norm(), 1e-5f) << i;
      EXPECT_EQ(theirs.points[i].getVector3fMap(), ours.points[i].getVector3fMap()) << i;
      EXPECT_EQ(ours.points[i].intensity, p.intensity) << i;
      ++i;
    }
  }
}

TEST(KeyframeMap, PointsLieOnTheRenderedSurfacesWithTheirImageIntensity) {
  // Each map point, taken into the ground-truth body pose of its keyframe,
  // must land on the rendered surface (the LiDAR depth of a selected point is
  // accurate to ~0.1%, docs/measurements.md) and, in the first keyframe (exactly at the
  // origin), show the image intensity it carries.
  const MappedRun& run = Campus();
  std::vector<double> depth_errors, intensity_errors;
  for (std::size_t k = 0; k < run.keyframes.size(); ++k) {
    const Keyframe& keyframe = run.keyframes[k];
    const Eigen::Isometry3d T_b_w_truth = GroundTruthPose(run, keyframe.timestamp).inverse();
    const Frame frame = k == 0 ? run.reader->ReadFrame(0) : Frame();
    const std::vector<cv::Mat> depths = run.Depths(keyframe.index);
    for (const KeyframePoint& p : keyframe.points) {
      const Eigen::Vector3d p_w = keyframe.T_w_b * p.p_b.cast<double>();
      const std::vector<View> views = Views(run, T_b_w_truth * p_w, depths);
      if (views.empty()) continue;
      double depth_error = std::numeric_limits<double>::infinity();
      double intensity_error = std::numeric_limits<double>::infinity();
      for (const View& view : views) {
        depth_error = std::min(depth_error, view.depth_error);
        // Where cameras overlap, the point is seen by more than one: its host is
        // one of those that see it on the surface.
        if (k == 0 && view.depth_error < 0.01) {
          const ImageSampler image(frame.images[view.camera]);
          const double difference = std::abs(image(view.pixel.x(), view.pixel.y()) - p.intensity);
          intensity_error = std::min(intensity_error, difference);
        }
      }
      depth_errors.push_back(depth_error);
      if (std::isfinite(intensity_error)) intensity_errors.push_back(intensity_error);
    }
  }
  ASSERT_GT(depth_errors.size(), 500u);
  ASSERT_GT(intensity_errors.size(), 100u);
  std::sort(depth_errors.begin(), depth_errors.end());
  std::sort(intensity_errors.begin(), intensity_errors.end());
  const double median_depth = depth_errors[depth_errors.size() / 2];
  const double p90_depth = depth_errors[depth_errors.size() * 9 / 10];
  std::printf("map points vs rendered depth: median %.3f%%, 90%% below %.3f%%; intensity median %.3f\n",
              100 * median_depth, 100 * p90_depth, intensity_errors[intensity_errors.size() / 2]);
  EXPECT_LT(median_depth, 0.005);
  EXPECT_LT(p90_depth, 0.02);
  EXPECT_LT(intensity_errors[intensity_errors.size() / 2], 0.01);
  EXPECT_LT(intensity_errors[intensity_errors.size() * 9 / 10], 1.0);
}

}  // namespace
}  // namespace pdlvo
