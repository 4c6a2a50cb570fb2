#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <opencv2/imgcodecs.hpp>

#include "io/sequence.h"
#include "lidar/lidar_deskew.h"
#include "odometry/frontend/depth_evaluation.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "synthetic/synthesizer.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

const std::string kScenarios = PDLVO_DATA_DIR "/scenarios";

struct Rendered {
  std::unique_ptr<testing::TempDir> dir;
  std::unique_ptr<SequenceReader> reader;
};

Rendered Render(const synthetic::Scenario& scenario, int frames, double scale) {
  Rendered r;
  r.dir = std::make_unique<testing::TempDir>();
  synthetic::SynthesisOptions options;
  options.frames = frames;
  options.scale = scale;
  options.write_depth = true;
  synthetic::SynthesizeSequence(scenario, r.dir->File("seq"), options);
  r.reader = std::make_unique<SequenceReader>(r.dir->File("seq"));
  return r;
}

cv::Mat Depth(const Rendered& r, int camera, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "/%06d.png", frame);
  return cv::imread(r.dir->File("seq/depth/cam" + std::to_string(camera)) + name, cv::IMREAD_UNCHANGED);
}

// Pooled relative depth errors of the selected points of a frame.
void Errors(const Rendered& r, int frame, const LidarScan& scan, double* median, double* outliers, int* count) {
  const Frame f = r.reader->ReadFrame(frame);
  const auto points = SelectPoints(f.images, r.reader->rig(), ProjectScan(scan, r.reader->rig(), {}), {});
  std::vector<double> errors;
  for (const DepthPoint& p : points) {
    const double gt = GroundTruthDepthAt(Depth(r, p.camera, frame), p.pixel);
    if (gt > 0.0) errors.push_back(std::abs(p.depth - gt) / gt);
  }
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  *median = errors[errors.size() / 2];
  *outliers = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 0.05; }) /
              static_cast<double>(errors.size());
  *count = static_cast<int>(errors.size());
}

TEST(Frontend, SelectedDepthsAreAccurateOnCampusAndIndoor) {
  for (const std::string name : {"campus_day", "indoor"}) {
    const Rendered r = Render(synthetic::ReadScenarioYaml(kScenarios + "/" + name + ".yaml"), 3, 0.5);
    for (int frame : {1, 2}) {
      double median, outliers;
      int count;
      Errors(r, frame, r.reader->ReadFrame(frame).scan, &median, &outliers, &count);
      EXPECT_GT(count, 1000) << name;
      EXPECT_LT(median, 0.01) << name << " frame " << frame;
      EXPECT_LT(outliers, 0.02) << name << " frame " << frame;
    }
  }
}

// Pooled relative depth errors of all projections of a scan (not only the
// selected points: at quarter size few are selected).
void ProjectionErrors(const Rendered& r, int frame, const LidarScan& scan, double* median, double* outliers) {
  std::vector<double> errors;
  const auto projections = ProjectScan(scan, r.reader->rig(), {});
  for (int c = 0; c < r.reader->rig().num_cameras(); ++c) {
    const cv::Mat depth = Depth(r, c, frame);
    for (const LidarProjection& p : projections[c]) {
      const double gt = GroundTruthDepthAt(depth, p.pixel);
      if (gt > 0.0) errors.push_back(std::abs(p.depth - gt) / gt);
    }
  }
  ASSERT_GT(errors.size(), 10000u);
  std::sort(errors.begin(), errors.end());
  *median = errors[errors.size() / 2];
  *outliers = std::count_if(errors.begin(), errors.end(), [](double e) { return e > 0.05; }) /
              static_cast<double>(errors.size());
}

TEST(Frontend, DeskewLowersTheDepthErrorAtCarSpeed) {
  const synthetic::Scenario scenario = synthetic::ReadScenarioYaml(kScenarios + "/car_speed.yaml");
  ASSERT_TRUE(scenario.lidar_sweep.motion_distortion);
  const Rendered r = Render(scenario, 40, 0.25);  // reach full speed
  const int frame = 38;
  const Frame f = r.reader->ReadFrame(frame);
  ASSERT_TRUE(f.scan.has_time());
  const auto& gt = *r.reader->ground_truth();
  const Eigen::Isometry3d T_bl = r.reader->rig().T_body_lidar;
  const Vector6d twist =
      SE3Log((gt[frame - 1].T_w_b * T_bl).inverse() * (gt[frame + 1].T_w_b * T_bl)) / (gt[frame + 1].t - gt[frame - 1].t);
  double raw_median, raw_outliers, fixed_median, fixed_outliers;
  ProjectionErrors(r, frame, f.scan, &raw_median, &raw_outliers);
  ProjectionErrors(r, frame, DeskewScan(f.scan, twist), &fixed_median, &fixed_outliers);
  std::printf("car_speed frame %d, all projections: raw median %.4f outliers %.4f; deskewed median %.4f outliers %.4f\n", frame,
              raw_median, raw_outliers, fixed_median, fixed_outliers);
  EXPECT_LT(fixed_median, 0.7 * raw_median);
  EXPECT_LT(fixed_outliers, raw_outliers);
}

// Deskewing to another time is deskewing to the frame time, then moving the
// sensor along the motion to that time; a scan without per-point times
// counts as measured at the frame time.
TEST(Frontend, DeskewToAnotherTimeIsDeskewThenTheMotionThere) {
  LidarScan scan;
  for (int i = 0; i < 200; ++i) {
    pcl::PointXYZI p;
    p.x = 10.0f * std::cos(0.1f * i);
    p.y = 10.0f * std::sin(0.1f * i);
    p.z = 0.01f * i - 1.0f;
    scan.points.push_back(p);
    scan.time.push_back(-0.1f + 0.0005f * i);
  }
  Vector6d twist;
  twist << 8.0, 0.3, 0.1, 0.01, -0.02, 0.3;
  const double to_time = -0.06;
  const LidarScan at_frame = DeskewScan(scan, twist);
  const LidarScan there = DeskewScan(scan, twist, to_time);
  const Eigen::Isometry3d T_there_frame = SE3Exp(-to_time * twist);
  LidarScan timeless = scan;
  timeless.time.clear();
  const LidarScan rigid = DeskewScan(timeless, twist, to_time);
  ASSERT_EQ(there.size(), scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d expected = T_there_frame * at_frame.points[i].getVector3fMap().cast<double>();
    EXPECT_LT((there.points[i].getVector3fMap().cast<double>() - expected).norm(), 1e-4) << i;
    const Eigen::Vector3d moved = T_there_frame * scan.points[i].getVector3fMap().cast<double>();
    EXPECT_LT((rigid.points[i].getVector3fMap().cast<double>() - moved).norm(), 1e-4) << i;
  }
  // 8 m/s over 60 ms: half a metre at least.
  EXPECT_GT((there.points[100].getVector3fMap() - at_frame.points[100].getVector3fMap()).norm(), 0.48);
  EXPECT_EQ(DeskewScan(timeless, twist).points[7].x, scan.points[7].x);
}

// The selection gives footprint depths from the level asked for, none by
// default; the same points either way.
TEST(Frontend, SelectionGivesFootprintDepthsWhenAsked) {
  const Rendered r = Render(synthetic::ReadScenarioYaml(kScenarios + "/campus_day.yaml"), 1, 0.5);
  const Frame f = r.reader->ReadFrame(0);
  const auto projections = ProjectScan(f.scan, r.reader->rig(), {});
  SelectionOptions options;
  const std::vector<DepthPoint> plain = SelectPoints(f.images, r.reader->rig(), projections, options);
  options.footprint_from_level = 2;
  const std::vector<DepthPoint> footprint = SelectPoints(f.images, r.reader->rig(), projections, options);
  ASSERT_EQ(plain.size(), footprint.size());
  ASSERT_GT(plain.size(), 100u);
  int moved = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].pixel, footprint[i].pixel);
    for (int k = 1; k <= kMaxCoarseDepthLevels; ++k) EXPECT_EQ(DepthAtLevel(plain[i], k), plain[i].depth);
    EXPECT_EQ(DepthAtLevel(footprint[i], 1), footprint[i].depth);
    EXPECT_GT(footprint[i].coarse_depths[1], 0.0);
    moved += std::abs(DepthAtLevel(footprint[i], 4) / footprint[i].depth - 1.0) > 0.05;
  }
  // Most footprints at level 4 (56 px around the point) hold other depths.
  std::printf("%d of %zu points take a level-4 depth more than 5%% from their own\n", moved, plain.size());
  EXPECT_GT(moved, static_cast<int>(plain.size()) / 4);
}

TEST(Frontend, BudgetIsSharedFairlyAndABlindedCameraGetsNone) {
  synthetic::Scenario scenario = synthetic::ReadScenarioYaml(kScenarios + "/front_overexposed.yaml");
  scenario.effects[0].first_frame = 1;
  scenario.effects[0].last_frame = 1;
  const Rendered r = Render(scenario, 2, 0.5);
  const int blind = scenario.effects[0].camera;
  for (int frame : {0, 1}) {
    const Frame f = r.reader->ReadFrame(frame);
    SelectionStats stats;
    SelectionOptions options;
    SelectPoints(f.images, r.reader->rig(), ProjectScan(f.scan, r.reader->rig(), {}), options, &stats);
    const double fair = options.target_total / 5.0;
    for (int c = 0; c < 5; ++c) {
      if (frame == 1 && c == blind) {
        EXPECT_LT(stats.selected[c], 0.05 * fair) << "blinded camera";
      } else {
        // A camera with candidates gets at least half its fair share, or all it has.
        EXPECT_GE(stats.selected[c], std::min<double>(stats.candidates[c], 0.5 * fair))
            << "frame " << frame << " camera " << c;
      }
    }
    // The shares of cameras with few candidates go to the others.
    const int total = std::accumulate(stats.selected.begin(), stats.selected.end(), 0);
    const int available = std::accumulate(stats.candidates.begin(), stats.candidates.end(), 0);
    EXPECT_GE(total, std::min(available, options.target_total) - 5);
  }
}

TEST(Frontend, ShareBudgetWaterFills) {
  EXPECT_EQ(ShareBudget({1000, 1000, 1000, 1000, 1000}, 2000), (std::vector<int>{400, 400, 400, 400, 400}));
  EXPECT_EQ(ShareBudget({0, 1000, 1000, 50, 1000}, 2000), (std::vector<int>{0, 650, 650, 50, 650}));
  EXPECT_EQ(ShareBudget({10, 20}, 2000), (std::vector<int>{10, 20}));
}

Rig OneCameraRig() {
  Rig rig;
  RigCamera cam;
  cam.name = "front";
  cam.intrinsics = PinholeCamera{200, 100, 100.0, 100.0, 99.5, 49.5};
  // Camera looks along LiDAR/body +x; camera x = -body y, camera y = -body z.
  Eigen::Matrix3d R_cam_body;
  R_cam_body << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  cam.T_cam_body = MakeIsometry(R_cam_body, Eigen::Vector3d::Zero());
  rig.cameras.push_back(cam);
  return rig;
}

// Scan lines 6 px apart (returns 1 px apart along each), the depth stepping
// from 10 m to 6 m between the lines at v = 44 and v = 50: those two lines
// agree along themselves (the 4 px neighbourhood sees only its own line) but
// not with the line beyond the step. They are taken only to fill the budget.
TEST(Frontend, PointsThatAgreeAcrossScanLinesComeFirst) {
  const Rig rig = OneCameraRig();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> texture(20.0f, 220.0f);
  ImageF image(rig.cameras[0].intrinsics.height, rig.cameras[0].intrinsics.width);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) image(y, x) = texture(rng);
  std::vector<std::vector<LidarProjection>> projections(1);
  for (int v = 8; v <= 92; v += 6)
    for (int u = 5; u <= 194; ++u)
      projections[0].push_back({Eigen::Vector2d(u + 0.3, v + 0.2), v <= 44 ? 10.0 : 6.0,
                                static_cast<int>(projections[0].size())});
  const auto at_the_step = [](const DepthPoint& p) { return std::abs(p.pixel.y() - 44.2) < 1.0 || std::abs(p.pixel.y() - 50.2) < 1.0; };
  const auto select_and_count_at_step = [&](const SelectionOptions& options, SelectionStats* stats) {
    const std::vector<DepthPoint> points = SelectPoints({image}, rig, projections, options, stats);
    return std::make_pair(static_cast<int>(points.size()),
                          static_cast<int>(std::count_if(points.begin(), points.end(), at_the_step)));
  };
  SelectionOptions options;
  options.target_total = 300;
  SelectionStats stats;
  const auto [preferred, preferred_at_step] = select_and_count_at_step(options, &stats);
  EXPECT_EQ(preferred, 300);
  EXPECT_EQ(preferred_at_step, 0);
  EXPECT_EQ(stats.selected_across_lines[0], 300);
  const int candidates = stats.candidates[0];
  ASSERT_GT(candidates, 600);

  options.line_spacings = 0.0;  // no preference: the step's lines get their share
  const auto [plain, plain_at_step] = select_and_count_at_step(options, &stats);
  EXPECT_EQ(plain, 300);
  EXPECT_GT(plain_at_step, 300 / 15);
  EXPECT_EQ(stats.selected_across_lines[0], 300);

  options.line_spacings = 1.5;  // a budget for every candidate takes the step's lines too
  options.target_total = candidates;
  const auto [all, all_at_step] = select_and_count_at_step(options, &stats);
  EXPECT_EQ(all, candidates);
  EXPECT_GT(all_at_step, candidates / 15);
  EXPECT_EQ(stats.selected_across_lines[0], all - all_at_step);

  const int agreeing = all - all_at_step;  // a budget for those and 20 more: the step's lines give the 20
  options.target_total = agreeing + 20;
  const auto [filled, filled_at_step] = select_and_count_at_step(options, &stats);
  EXPECT_EQ(filled, agreeing + 20);
  EXPECT_EQ(filled_at_step, 20);
  EXPECT_EQ(stats.selected_across_lines[0], agreeing);
}

TEST(Frontend, NearSurfaceWinsBehindAPole) {
  // A wall at x = 10 m and a pole (0.2 m wide) at x = 3 m in front of it.
  LidarScan scan;
  auto add = [&](double x, double y, double z) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    p.intensity = 0.5f;
    scan.points.push_back(p);
  };
  for (double y = -4; y <= 4; y += 0.05)
    for (double z = -1; z <= 1; z += 0.1) add(10.0, y, z);
  for (double y = -0.1; y <= 0.1; y += 0.02)
    for (double z = -1; z <= 1; z += 0.02) add(3.0, y, z);  // dense: a pixel-scale z-buffer
  const Rig rig = OneCameraRig();
  const auto projections = ProjectScan(scan, rig, {});
  int pole = 0;
  for (const LidarProjection& p : projections[0]) {
    const double u = p.pixel.x();
    // The pole covers |u - cx| <= 100 * 0.1 / 3 = 3.3 px; the wall behind it must not survive there.
    if (std::abs(u - 99.5) < 3.3) {
      EXPECT_LT(p.depth, 5.0) << "a wall point behind the pole at u = " << u;
    }
    if (p.depth < 5.0) ++pole;
  }
  EXPECT_GT(pole, 150);
}

TEST(Frontend, OcclusionTestFindsWhatASearchOfAllPairsFinds) {
  // Random points 2-20 m ahead; for radii below, at and above the grid's
  // smallest cell (8 px), the survivors must be exactly those that no other
  // projection within the radius is in front of.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> lateral(-1.0, 1.0), depth(2.0, 20.0);
  LidarScan scan;
  for (int i = 0; i < 3000; ++i) {
    const double x = depth(rng);
    pcl::PointXYZI p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(lateral(rng) * x);
    p.z = static_cast<float>(0.5 * lateral(rng) * x);
    p.intensity = 0.5f;
    scan.points.push_back(p);
  }
  const Rig rig = OneCameraRig();
  ProjectionOptions none_hidden;
  none_hidden.occlusion_ratio = 1.0;  // nothing is nearer than depth x 0
  const std::vector<LidarProjection> all = ProjectScan(scan, rig, none_hidden).front();
  ASSERT_GT(all.size(), 1000u);
  for (double radius : {0.7, 3.0, 8.0, 12.5}) {
    ProjectionOptions options;
    options.occlusion_radius_px = radius;
    std::vector<int> expected;
    for (const LidarProjection& p : all) {
      const bool hidden = std::any_of(all.begin(), all.end(), [&](const LidarProjection& o) {
        return o.depth < p.depth * (1.0 - options.occlusion_ratio) && (o.pixel - p.pixel).squaredNorm() <= radius * radius;
      });
      if (!hidden) expected.push_back(p.point_index);
    }
    const std::vector<std::vector<LidarProjection>> projected = ProjectScan(scan, rig, options);
    std::vector<int> kept;
    for (const LidarProjection& p : projected[0]) kept.push_back(p.point_index);
    EXPECT_EQ(kept, expected) << "radius " << radius;
    EXPECT_LT(kept.size(), all.size()) << "radius " << radius << " hides nothing: the test tells nothing";
  }
}

TEST(Frontend, EmptyAndNanScansAreHandled) {
  const Rig rig = OneCameraRig();
  LidarScan empty;
  const auto none = ProjectScan(empty, rig, {});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(none[0].empty());
  LidarScan nan_scan;
  pcl::PointXYZI p;
  p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  nan_scan.points.push_back(p);
  p.x = -5;  // behind the camera
  p.y = p.z = 0;
  nan_scan.points.push_back(p);
  EXPECT_TRUE(ProjectScan(nan_scan, rig, {})[0].empty());
  SelectionStats stats;
  const std::vector<ImageF> images = {ImageF(100, 200, 100.0f)};
  EXPECT_TRUE(SelectPoints(images, rig, none, {}, &stats).empty());
  EXPECT_EQ(stats.candidates[0], 0);
  // A missing image (empty) gives no points either.
  EXPECT_TRUE(SelectPoints({ImageF()}, rig, none, {}, &stats).empty());
}

}  // namespace
}  // namespace pdlvo
