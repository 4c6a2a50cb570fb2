#include "synthetic/synthesizer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "common/errors.h"
#include "io/sequence.h"
#include "synthetic/camera_simulator.h"
#include "synthetic/world.h"
#include "testing/temp_dir.h"

namespace pdlvo::synthetic {
namespace {

namespace fs = std::filesystem;

const std::string kScenarios = PDLVO_DATA_DIR "/scenarios";

Scenario Load(const std::string& name) { return ReadScenarioYaml(kScenarios + "/" + name + ".yaml"); }

// Two frames at a quarter of the size: enough to check what is written.
SynthesisOptions TwoSmallFrames() {
  SynthesisOptions options;
  options.frames = 2;
  options.scale = 0.25;
  return options;
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(Synthesizer, EveryScenarioParsesAndRendersTwoFramesAtQuarterScale) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const Scenario scenario = ReadScenarioYaml(entry.path().string());
    EXPECT_GE(scenario.frames, 300) << entry.path();
    testing::TempDir dir;
    SynthesisOptions options = TwoSmallFrames();
    SynthesizeSequence(scenario, dir.File("seq"), options);
    const SequenceReader reader(dir.File("seq"));
    ASSERT_EQ(reader.num_frames(), 2) << entry.path();
    ASSERT_TRUE(reader.ground_truth().has_value());
    const Frame frame = reader.ReadFrame(1);
    EXPECT_EQ(static_cast<int>(frame.images.size()), scenario.rig.num_cameras());
    EXPECT_GT(frame.scan.size(), 1000u) << entry.path();
    for (const ImageF& image : frame.images) {
      cv::Scalar mean, stddev;
      cv::meanStdDev(image, mean, stddev);
      EXPECT_GT(stddev[0], 3.0) << entry.path() << ": an image without structure";
    }
  }
  EXPECT_GE(count, 7);
}

TEST(Synthesizer, WritesTheNcltLayoutDeterministically) {
  const Scenario scenario = Load("campus_day");
  testing::TempDir dir;
  SynthesisOptions options = TwoSmallFrames();
  options.format = SynthesisOptions::Format::kNclt;
  SynthesizeSequence(scenario, dir.File("a"), options);
  SynthesizeSequence(scenario, dir.File("b"), options);
  const fs::path session = fs::path(dir.File("a")) / scenario.name;
  int tiffs = 0, scans = 0;
  for (int k = 1; k <= 5; ++k)
    for (const auto& e : fs::directory_iterator(session / "lb3" / ("Cam" + std::to_string(k)))) tiffs += e.path().extension() == ".tiff";
  for (const auto& e : fs::directory_iterator(session / "velodyne_sync")) scans += e.path().extension() == ".bin";
  EXPECT_EQ(tiffs, 10);
  EXPECT_EQ(scans, 2);
  EXPECT_TRUE(fs::exists(session / ("groundtruth_" + scenario.name + ".csv")));
  EXPECT_TRUE(fs::exists(fs::path(dir.File("a")) / "cam_params" / "K_cam1.csv"));
  for (const auto& entry : fs::recursive_directory_iterator(dir.File("a"))) {
    if (!entry.is_regular_file() || entry.path().extension() == ".txt") continue;  // skip the large identity maps
    const fs::path other = fs::path(dir.File("b")) / fs::relative(entry.path(), dir.File("a"));
    EXPECT_EQ(ReadBytes(entry.path()), ReadBytes(other)) << entry.path();
  }
}

TEST(Synthesizer, SameSeedGivesIdenticalFilesWhateverTheThreads) {
  const Scenario scenario = Load("campus_day");
  testing::TempDir dir;
  SynthesisOptions options = TwoSmallFrames();
  options.write_depth = true;
  options.num_threads = 1;
  SynthesizeSequence(scenario, dir.File("a"), options);
  options.num_threads = 2;
  SynthesizeSequence(scenario, dir.File("b"), options);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.File("a"))) {
    if (!entry.is_regular_file()) continue;
    const fs::path other = fs::path(dir.File("b")) / fs::relative(entry.path(), dir.File("a"));
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(ReadBytes(entry.path()), ReadBytes(other)) << entry.path();
    ++files;
  }
  EXPECT_GT(files, 20);
}

TEST(Synthesizer, PgmImagesHoldTheSameFramesAsPng) {
  const Scenario scenario = Load("campus_day");
  testing::TempDir dir;
  SynthesisOptions options = TwoSmallFrames();
  SynthesizeSequence(scenario, dir.File("png"), options);
  options.image_format = ImageFormat::kPgm;
  SynthesizeSequence(scenario, dir.File("pgm"), options);
  const SequenceReader png(dir.File("png")), pgm(dir.File("pgm"));
  EXPECT_EQ(fs::path(pgm.ImagePath(0, 0)).extension(), ".pgm");
  for (int i = 0; i < 2; ++i) {
    const Frame a = png.ReadFrame(i), b = pgm.ReadFrame(i);
    ASSERT_EQ(a.images.size(), b.images.size());
    for (std::size_t c = 0; c < a.images.size(); ++c) EXPECT_EQ(cv::norm(a.images[c], b.images[c], cv::NORM_INF), 0.0);
  }
}

// A camera whose single pixel looks through sub-pixel position uv of `camera`.
PinholeCamera PixelAt(const PinholeCamera& camera, const Eigen::Vector2d& uv) {
  PinholeCamera one = camera;
  one.width = one.height = 1;
  one.cx = camera.cx - uv.x();
  one.cy = camera.cy - uv.y();
  return one;
}

// Renders one camera at time t0, reprojects random pixels with their depth
// and the ground-truth poses into the same or the next camera at time t1, and
// renders the ray through the exact reprojection: a Lambertian surface point
// must look the same from both.
TEST(Synthesizer, GeometryIsExactBetweenFramesAndCameras) {
  const Scenario scenario = Load("campus_day");
  const Rig rig = ScaleRig(scenario.rig, 0.25);
  const SmoothTrajectory trajectory(scenario.motion, 20.0);
  const World world = BuildWorld(scenario.world, trajectory.Path(0.5));
  RenderOptions render = scenario.render;
  render.supersampling = 1;
  render.num_threads = 1;
  const double t0 = 6.0, t1 = 6.4;
  std::mt19937 rng(5);
  std::vector<double> differences;
  for (int c = 0; c < rig.num_cameras(); ++c) {
    for (int target : {c, (c + 1) % rig.num_cameras()}) {
      const RigCamera& a = rig.cameras[c];
      const RigCamera& b = rig.cameras[target];
      const Eigen::Isometry3d T_scene_a = trajectory.T_scene_body(t0) * a.T_cam_body.inverse();
      const Eigen::Isometry3d T_scene_b = trajectory.T_scene_body(t1) * b.T_cam_body.inverse();
      ImageF La, Da;
      RenderRadiance(*world.scene, a.intrinsics, T_scene_a, render, &La, &Da);
      std::uniform_int_distribution<int> U(0, a.intrinsics.width - 1), V(0, a.intrinsics.height - 1);
      for (int k = 0; k < 300; ++k) {
        const int u = U(rng), v = V(rng);
        const double d = Da(v, u);
        if (d <= 0.0) continue;  // sky
        const Eigen::Vector3d p_b = T_scene_b.inverse() * (T_scene_a * a.intrinsics.Unproject(Eigen::Vector2d(u, v), d));
        if (p_b.z() < 0.5) continue;
        const Eigen::Vector2d uv = b.intrinsics.Project(p_b);
        if (!b.intrinsics.IsInside(uv)) continue;
        ImageF Lb, Db;
        RenderRadiance(*world.scene, PixelAt(b.intrinsics, uv), T_scene_b, render, &Lb, &Db);
        if (std::abs(Db(0, 0) - p_b.z()) > 1e-6 * p_b.z() + 1e-6) continue;  // occluded in b
        differences.push_back(std::abs(Lb(0, 0) - La(v, u)) / std::max(1e-3, static_cast<double>(La(v, u))));
      }
    }
  }
  ASSERT_GT(differences.size(), 500u);
  // The same surface point from another pose differs only by the
  // distance-dependent band limit of its texture (and rare highlights).
  EXPECT_LT(Median(differences), 0.01);
  const double within = std::count_if(differences.begin(), differences.end(), [](double x) { return x < 0.05; });
  EXPECT_GT(within / differences.size(), 0.9);
}

TEST(Synthesizer, LidarPointsLieOnTheRenderedSurfaces) {
  Scenario scenario = Load("campus_day");
  testing::TempDir dir;
  SynthesisOptions options;
  options.frames = 1;
  options.scale = 0.25;
  options.write_depth = true;
  SynthesizeSequence(scenario, dir.File("seq"), options);
  const SequenceReader reader(dir.File("seq"));
  const Frame frame = reader.ReadFrame(0);
  int checked = 0, on_surface = 0;
  for (int c = 0; c < reader.rig().num_cameras(); ++c) {
    const RigCamera& cam = reader.rig().cameras[c];
    const cv::Mat depth = cv::imread(dir.File("seq/depth/cam" + std::to_string(c) + "/000000.png"), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16UC1);
    const Eigen::Isometry3d T_cam_lidar = cam.T_cam_body * reader.rig().T_body_lidar;
    for (const auto& p : frame.scan.points) {
      const Eigen::Vector3d q = T_cam_lidar * Eigen::Vector3d(p.x, p.y, p.z);
      if (q.z() < 1.0) continue;
      const Eigen::Vector2d uv = cam.intrinsics.Project(q);
      if (!cam.intrinsics.IsInside(uv, 1.0)) continue;
      // On a plane, 1 / z is affine in the image: bilinear interpolation of
      // inverse depth between four pixels of one surface is exact.
      const int x0 = static_cast<int>(uv.x()), y0 = static_cast<int>(uv.y());
      const double fx = uv.x() - x0, fy = uv.y() - y0;
      double d[4];
      bool valid = true;
      for (int k = 0; k < 4; ++k) {
        d[k] = depth.at<uint16_t>(y0 + k / 2, x0 + k % 2) / 1000.0;
        valid = valid && d[k] > 0.0;
      }
      if (!valid || *std::max_element(d, d + 4) > 1.1 * *std::min_element(d, d + 4)) continue;  // an edge
      const double inv = (1 - fy) * ((1 - fx) / d[0] + fx / d[1]) + fy * ((1 - fx) / d[2] + fx / d[3]);
      ++checked;
      if (std::abs(1.0 / inv - q.z()) < 3 * scenario.lidar.range_noise_m + 0.002) ++on_surface;
    }
  }
  ASSERT_GT(checked, 1000);
  // Misses are grazing or edge pixels, where the nearest depth pixel sees another surface.
  EXPECT_GT(static_cast<double>(on_surface) / checked, 0.9);
}

TEST(Synthesizer, OverExposureSaturatesTheScheduledCameraOnly) {
  Scenario scenario = Load("front_overexposed");
  scenario.effects[0].first_frame = 1;
  scenario.effects[0].last_frame = 1;
  testing::TempDir dir;
  SynthesisOptions options;
  options.frames = 3;
  options.scale = 0.25;
  SynthesizeSequence(scenario, dir.File("seq"), options);
  const SequenceReader reader(dir.File("seq"));
  const int front = scenario.effects[0].camera;
  auto saturated = [](const ImageF& img) { return cv::countNonZero(img >= 254.5f) / static_cast<double>(img.total()); };
  for (int k = 0; k < 3; ++k) {
    const Frame frame = reader.ReadFrame(k);
    for (int c = 0; c < reader.rig().num_cameras(); ++c) {
      if (c == front && k == 1) {
        EXPECT_GT(saturated(frame.images[c]), 0.6) << "frame " << k << " camera " << c;
      } else {
        EXPECT_LT(saturated(frame.images[c]), 0.2) << "frame " << k << " camera " << c;
      }
    }
  }
}

TEST(CameraSensor, CamerasExposeDifferentlyAndAdaptOverFrames) {
  const ImageF radiance(40, 50, 0.8f);
  SensorOptions options;
  options.read_noise_dn = 0.0;
  options.shot_noise = 0.0;
  options.vignetting = 0.0;
  std::vector<double> means;
  for (int c = 0; c < 5; ++c) {
    CameraSensor sensor(options, c, 3);
    std::mt19937_64 rng(1);
    means.push_back(cv::mean(sensor.Expose(radiance, 1.0, rng))[0]);
  }
  EXPECT_GT(*std::max_element(means.begin(), means.end()) - *std::min_element(means.begin(), means.end()), 5.0);
  // A brighter scene is first brighter, then pulled back by the auto exposure.
  CameraSensor sensor(options, 0, 3);
  std::mt19937_64 rng(1);
  const double before = cv::mean(sensor.Expose(radiance, 1.0, rng))[0];
  const ImageF brighter(40, 50, 1.6f);
  const double jump = cv::mean(sensor.Expose(brighter, 1.0, rng))[0];
  double later = jump;
  for (int k = 0; k < 20; ++k) later = cv::mean(sensor.Expose(brighter, 1.0, rng))[0];
  EXPECT_GT(jump, before + 5.0);
  EXPECT_NEAR(later, before, 2.0);
  EXPECT_EQ(cv::mean(sensor.Expose(brighter, 0.0, rng))[0], 0.0);  // blackout
}

TEST(Scenario, BadFilesRaiseErrorsNamingTheKey) {
  testing::TempDir dir;
  const std::string good = ReadBytes(kScenarios + "/campus_day.yaml");
  auto message_of = [&](const std::string& text) {
    std::string with_rig = text;
    const auto pos = with_rig.find("rig: ../rigs/");
    if (pos != std::string::npos) with_rig.replace(pos, 13, std::string("rig: ") + PDLVO_DATA_DIR + "/rigs/");
    dir.Write("s.yaml", with_rig);
    try {
      ReadScenarioYaml(dir.File("s.yaml"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message_of(good), "no error");
  std::string typo = good;
  typo.replace(typo.find("rate_hz"), 7, "rate_hzz");
  EXPECT_NE(message_of(typo).find("rate_hz"), std::string::npos);
  std::string bad_segment = good;
  bad_segment.replace(bad_segment.find("type: straight"), 14, "type: jump");
  EXPECT_NE(message_of(bad_segment).find("segments[0]: unknown segment type 'jump'"), std::string::npos);
  std::string bad_lidar = good;
  bad_lidar.replace(bad_lidar.find("hdl32e"), 6, "vlp16");
  EXPECT_NE(message_of(bad_lidar).find("lidar: model"), std::string::npos);
}

}  // namespace
}  // namespace pdlvo::synthetic
