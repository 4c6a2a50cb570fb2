// The NCLT reader: byte-level decoding, the calibration files, ground-truth
// interpolation, and a round trip through pdlvo_synth's NCLT layout against
// the pdlvo-format rendering of the same scenario.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/core.hpp>
#include <sstream>

#include "common/errors.h"
#include "geometry/xyz_rpy_pose.h"
#include "image/image_pyramid.h"
#include "io/nclt_calibration.h"
#include "io/nclt_ground_truth.h"
#include "io/nclt_reader.h"
#include "io/open_dataset.h"
#include "io/sequence.h"
#include "synthetic/scenario.h"
#include "synthetic/synthesizer.h"
#include "testing/input_error.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kUtimeBase = 1326031200000000;  // synthetic/nclt_writer.h

using testing::ErrorOf;

std::string Record(int x, int y, int z, int intensity, int laser) {
  const int values[3] = {x, y, z};
  std::string bytes;
  for (int v : values) {
    bytes += static_cast<char>(v & 0xff);
    bytes += static_cast<char>(v >> 8);
  }
  bytes += static_cast<char>(intensity);
  bytes += static_cast<char>(laser);
  return bytes;
}

// A U2D file of a W x H image whose every pixel samples (u + du, v + dv).
std::string ShiftMap(int width, int height, double du, double dv) {
  std::ostringstream out;
  out << "width/cols = " << width << " , height/rows = " << height << "\n";
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) out << v << " " << u << " " << v + dv << " " << u + du << "\n";
  return out.str();
}

TEST(NcltVelodyneSync, RecordsDecodeToMetres) {
  testing::TempDir tmp;
  // raw 20000 -> 0 m, 0 -> -100 m, 65535 -> 227.675 m, 20201 -> 1.005 m.
  tmp.Write("scan.bin", Record(20000, 0, 65535, 255, 7) + Record(20201, 19999, 20000, 51, 31));
  const LidarScan scan = ReadNcltVelodyneSync(tmp.File("scan.bin"));
  ASSERT_EQ(scan.size(), 2u);
  EXPECT_FALSE(scan.has_time());
  EXPECT_FLOAT_EQ(scan.points[0].x, 0.0f);
  EXPECT_FLOAT_EQ(scan.points[0].y, -100.0f);
  EXPECT_FLOAT_EQ(scan.points[0].z, 227.675f);
  EXPECT_FLOAT_EQ(scan.points[0].intensity, 1.0f);
  EXPECT_FLOAT_EQ(scan.points[1].x, 1.005f);
  EXPECT_FLOAT_EQ(scan.points[1].y, -0.005f);
  EXPECT_FLOAT_EQ(scan.points[1].intensity, 0.2f);
  tmp.Write("short.bin", Record(1, 2, 3, 4, 5) + "abc");
  EXPECT_EQ(ErrorOf([&] {
              ReadNcltVelodyneSync(tmp.File("short.bin"));
            }).find(tmp.File("short.bin") + ": truncated velodyne_sync scan: 11 bytes"),
            0u);
  EXPECT_EQ(ErrorOf([&] { ReadNcltVelodyneSync(tmp.File("none.bin")); }),
            tmp.File("none.bin") + ": scan file does not exist");
}

TEST(NcltCalibration, UndistortionMapAsUndistortPyReadsIt) {
  testing::TempDir tmp;
  tmp.Write("U2D_Cam3_3X2.txt",
            "width/cols = 3 , height/rows = 2\n0 0 0.5 1.25\n0 1 0 1\n0 2 0 2\n1 0 1 0\n1 1 1 1\n1 2 -3 7.5\n");
  EXPECT_EQ(FindNcltUndistortionMap(tmp.path(), 3), tmp.File("U2D_Cam3_3X2.txt"));
  const NcltUndistortionMap map = ReadNcltUndistortionMap(tmp.File("U2D_Cam3_3X2.txt"));
  ASSERT_EQ(map.map_u.cols, 3);
  ASSERT_EQ(map.map_u.rows, 2);
  EXPECT_EQ(map.map_v(0, 0), 0.5f);  // "v u v_src u_src"
  EXPECT_EQ(map.map_u(0, 0), 1.25f);
  EXPECT_EQ(map.map_u(1, 2), 7.5f);
  EXPECT_EQ(map.map_v(1, 2), -3.0f);
  // (0, 0) samples inside the image, (1, 2) outside: the mask says so.
  const cv::Mat1b mask = NcltOutputMask(map, 1, false);
  ASSERT_FALSE(mask.empty());
  EXPECT_EQ(mask(0, 0), 255);
  EXPECT_EQ(mask(1, 2), 0);

  const std::string header = "width/cols = 2 , height/rows = 1\n";
  const std::pair<std::string, std::string> faults[] = {
      {"width = 2, height = 1\n0 0 0 0\n0 1 0 1\n", "line 1: expected 'width/cols = W , height/rows = H'"},
      {header + "0 0 0 0\n", "has 1 pixels, the header says 2x1"},
      {header + "0 0 0 0\n0 0 0 1\n", "line 3: pixel given twice"},
      {header + "0 0 0 0\n0 2 0 1\n", "line 3: pixel (v, u) outside the 2x1 image"},
      {header + "0 0 0 0\n0 1 0\n", "line 3: expected 'v u v_src u_src', got '0 1 0'"},
      {header + "0 0 0 0\n0 1 0 x\n", "line 3: expected 'v u v_src u_src'"},
  };
  for (const auto& [text, message] : faults) {
    tmp.Write("bad.txt", text);
    const std::string error = ErrorOf([&] { ReadNcltUndistortionMap(tmp.File("bad.txt")); });
    EXPECT_EQ(error.find(tmp.File("bad.txt") + ": " + message), 0u) << error;
  }
  EXPECT_NE(ErrorOf([&] { FindNcltUndistortionMap(tmp.path(), 1); }).find("no U2D_Cam1_<W>X<H>.txt"),
            std::string::npos);
}

TEST(NcltCalibration, IntrinsicsPosesAndTheUprightCamera) {
  testing::TempDir tmp;
  tmp.Write("K_cam1.csv", "400.5,0,800.25\n0, 401.5, 610.75\n0,0,1\n");
  const PinholeCamera K = ReadNcltIntrinsics(tmp.File("K_cam1.csv"), 1616, 1232);
  EXPECT_EQ(K.fx, 400.5);
  EXPECT_EQ(K.fy, 401.5);
  EXPECT_EQ(K.cx, 800.25);
  EXPECT_EQ(K.cy, 610.75);
  // Halved (pyramid convention) and upright: 616 x 808 as the shipped rig.
  const PinholeCamera up = NcltOutputCamera(K, 2, true);
  EXPECT_EQ(up.width, 616);
  EXPECT_EQ(up.height, 808);
  const double cx_half = (800.25 + 0.5) / 2 - 0.5, cy_half = (610.75 + 0.5) / 2 - 0.5;
  EXPECT_DOUBLE_EQ(up.fx, 401.5 / 2);
  EXPECT_DOUBLE_EQ(up.fy, 400.5 / 2);
  EXPECT_DOUBLE_EQ(up.cx, 616 - 1 - cy_half);
  EXPECT_DOUBLE_EQ(up.cy, cx_half);
  // A point seen by the raw camera lands at the rotated pixel of the upright one.
  const Eigen::Isometry3d T_body_raw =
      MakeIsometry(SO3Exp(Eigen::Vector3d(0.3, -1.2, 0.4)), Eigen::Vector3d(0.1, 0.2, -1.0));
  const Eigen::Isometry3d T_body_up = NcltOutputExtrinsic(T_body_raw, true);
  const PinholeCamera raw_half = K.AtLevel(1);
  const Eigen::Vector3d p_body = T_body_raw * Eigen::Vector3d(0.3, -0.2, 5.0);
  const Eigen::Vector2d raw_px = raw_half.Project(Eigen::Vector3d(T_body_raw.inverse() * p_body));
  const Eigen::Vector2d up_px = up.Project(Eigen::Vector3d(T_body_up.inverse() * p_body));
  EXPECT_NEAR(up_px.x(), raw_half.height - 1 - raw_px.y(), 1e-9);  // u_up = H_r - 1 - v_raw
  EXPECT_NEAR(up_px.y(), raw_px.x(), 1e-9);                        // v_up = u_raw

  tmp.Write("K_bad.csv", "400,1,800\n0,401,610\n0,0,1\n");
  EXPECT_NE(ErrorOf([&] { ReadNcltIntrinsics(tmp.File("K_bad.csv"), 2, 2); }).find("K_bad.csv: not a camera matrix"),
            std::string::npos);
  tmp.Write("K_short.csv", "400,0,800\n0,401,610\n");
  EXPECT_NE(ErrorOf([&] { ReadNcltIntrinsics(tmp.File("K_short.csv"), 2, 2); }).find("expected 3 rows of 3 numbers"),
            std::string::npos);
  tmp.Write("x.csv", "0.014543, 0.039337, 0.000398, -138.449751, 89.703877, -66.518051\n");
  Vector6d x;
  x << 0.014543, 0.039337, 0.000398, -138.449751, 89.703877, -66.518051;
  EXPECT_LT((ReadNcltCameraPose(tmp.File("x.csv")).matrix() - XyzRpyDegreesToIsometry(x).matrix()).norm(), 1e-12);
  tmp.Write("x_bad.csv", "0.01, 0.03, nan, 1, 2, 3\n");
  EXPECT_EQ(ErrorOf([&] { ReadNcltCameraPose(tmp.File("x_bad.csv")); }),
            tmp.File("x_bad.csv") + ": line 1: 'nan' is not a finite number");
}

// NCLT's own x_lb3_c<k>.csv with x_body_lb3, upright, must orient the cameras
// as the shipped ethz-asl rig (an independent calibration of the same cameras):
// within 0.8-3.1 degrees. Their positions disagree by 67-80 cm (mostly z: NCLT
// puts the Ladybug3 1.23 m above the body origin, the ethz-asl file about
// 0.53 m), which is printed, not asserted: NCLT's numbers are the ones its
// velodyne_sync scans (body frame) are projected with by its own tools.
TEST(NcltCalibration, RealExtrinsicsMatchTheShippedRig) {
  PDLVO_NEEDS_SHARED_DATA("calibration/nclt_x_lb3_c1.csv");
  const Rig shipped = ReadRigYaml(PDLVO_DATA_DIR "/rigs/nclt_ladybug3_ds2.yaml");
  for (int k = 1; k <= 5; ++k) {
    const Eigen::Isometry3d T_lb3_c =
        ReadNcltCameraPose(PDLVO_SHARED_DIR "/data/calibration/nclt_x_lb3_c" + std::to_string(k) + ".csv");
    const Eigen::Isometry3d T_body_cam = NcltOutputExtrinsic(NcltBodyFromLadybug() * T_lb3_c, true);
    const Eigen::Matrix3d R_shipped = shipped.cameras[k - 1].T_cam_body.inverse().linear();
    const double angle_deg = Eigen::AngleAxisd(R_shipped.transpose() * T_body_cam.linear()).angle() * 180.0 / M_PI;
    const Eigen::Vector3d d =
        100.0 * (T_body_cam.translation() - shipped.cameras[k - 1].T_cam_body.inverse().translation());
    std::printf("Cam%d: NCLT's upright extrinsic minus the shipped rig's: %.2f deg, [%.1f %.1f %.1f] cm\n", k,
                angle_deg, d.x(), d.y(), d.z());
    EXPECT_LT(angle_deg, 5.0) << k;
  }
}

TEST(NcltGroundTruth, SkipsNanRowsAndInterpolatesWithSlerp) {
  testing::TempDir tmp;
  tmp.Write("gt.csv",
            "1000000,nan,nan,nan,nan,nan,nan\n"
            "2000000,1.0,2.0,3.0,0.0,0.0,0.0\n"
            "3000000,2.0,4.0,3.0,0.0,0.0,0.4\n"
            "4000000,2.0,4.0,3.0,0.2,0.1,0.4\n");
  int skipped = 0;
  const std::vector<NcltPose> poses = ReadNcltGroundTruth(tmp.File("gt.csv"), &skipped);
  EXPECT_EQ(skipped, 1);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_FALSE(InterpolateNcltPose(poses, 1999999));
  EXPECT_FALSE(InterpolateNcltPose(poses, 4000001));
  EXPECT_LT((InterpolateNcltPose(poses, 3000000)->matrix() - poses[1].T_local_body.matrix()).norm(), 1e-15);
  // A quarter of the way: translation linear, yaw a quarter of 0.4 (slerp about one axis).
  const Eigen::Isometry3d quarter = *InterpolateNcltPose(poses, 2250000);
  EXPECT_LT((quarter.translation() - Eigen::Vector3d(1.25, 2.5, 3.0)).norm(), 1e-12);
  EXPECT_LT((quarter.linear() - RpyRotation(0.0, 0.0, 0.1)).norm(), 1e-12);
  // Between two general rotations: on the geodesic, at the right fraction.
  const Eigen::Isometry3d third = *InterpolateNcltPose(poses, 3000000 + 1000000 / 3);
  const Eigen::Matrix3d Ra = poses[1].T_local_body.linear(), Rb = poses[2].T_local_body.linear();
  EXPECT_LT((third.linear() - Ra * SO3Exp(SO3Log(Eigen::Matrix3d(Ra.transpose() * Rb)) / 3.0)).norm(), 1e-6);

  tmp.Write("order.csv", "2000000,1,2,3,0,0,0\n2000000,1,2,3,0,0,0\n");
  EXPECT_EQ(ErrorOf([&] { ReadNcltGroundTruth(tmp.File("order.csv"), &skipped); }),
            tmp.File("order.csv") + ": line 2: utime does not increase");
  tmp.Write("cols.csv", "2000000,1,2,3,0,0\n");
  EXPECT_EQ(ErrorOf([&] { ReadNcltGroundTruth(tmp.File("cols.csv"), &skipped); }),
            tmp.File("cols.csv") + ": line 1: expected 'utime,x,y,z,roll,pitch,yaw'");
}

// campus_day, 3 frames at quarter size (154 x 202 upright), rendered in both
// layouts from the same seed.
struct RenderedPair {
  RenderedPair() {
    const synthetic::Scenario scenario = synthetic::ReadScenarioYaml(PDLVO_DATA_DIR "/scenarios/campus_day.yaml");
    synthetic::SynthesisOptions options;
    options.frames = 3;
    options.scale = 0.25;
    synthetic::SynthesizeSequence(scenario, dir.File("pdlvo"), options);
    options.format = synthetic::SynthesisOptions::Format::kNclt;
    synthetic::SynthesizeSequence(scenario, dir.File("nclt"), options);
    session = dir.File("nclt/" + scenario.name);
    pdlvo = std::make_unique<SequenceReader>(dir.File("pdlvo"));
  }
  testing::TempDir dir;
  std::string session;
  std::unique_ptr<SequenceReader> pdlvo;
};

const RenderedPair& Rendered() {
  static const RenderedPair rendered;
  return rendered;
}

NcltOptions FullSize() {
  NcltOptions options;
  options.downscale = 1;
  return options;
}

double MaxAbs(const Eigen::Matrix4d& m) { return m.cwiseAbs().maxCoeff(); }

TEST(NcltReader, RoundTripGivesThePdlvoRenderingBack) {
  const RenderedPair& r = Rendered();
  EXPECT_EQ(DetectDatasetFormat(r.session), DatasetFormat::kNclt);
  DatasetOptions open;
  open.nclt = FullSize();
  const std::unique_ptr<Dataset> nclt = OpenDataset(r.session, DatasetFormat::kAuto, open);
  const SequenceReader& pdlvo = *r.pdlvo;
  ASSERT_EQ(nclt->num_frames(), 3);
  EXPECT_TRUE(nclt->Warnings().empty());

  // Rig: same cameras to the digits the NCLT files hold.
  const Rig& a = nclt->rig();
  const Rig& b = pdlvo.rig();
  ASSERT_EQ(a.num_cameras(), 5);
  EXPECT_TRUE(a.T_body_lidar.matrix().isIdentity());
  for (int c = 0; c < 5; ++c) {
    const PinholeCamera& Ka = a.cameras[c].intrinsics;
    const PinholeCamera& Kb = b.cameras[c].intrinsics;
    EXPECT_EQ(a.cameras[c].name, b.cameras[c].name);
    EXPECT_EQ(Ka.width, Kb.width);
    EXPECT_EQ(Ka.height, Kb.height);
    EXPECT_NEAR(Ka.fx, Kb.fx, 1e-9);
    EXPECT_NEAR(Ka.fy, Kb.fy, 1e-9);
    EXPECT_NEAR(Ka.cx, Kb.cx, 1e-9);
    EXPECT_NEAR(Ka.cy, Kb.cy, 1e-9);
    EXPECT_LT(MaxAbs(a.cameras[c].T_cam_body.matrix() - b.cameras[c].T_cam_body.matrix()), 1e-6) << c;
    EXPECT_TRUE(a.cameras[c].mask.empty());  // identity maps sample inside everywhere
  }

  // Poses, times, images (identity undistortion: no resampling), points.
  ASSERT_TRUE(nclt->ground_truth());
  ASSERT_TRUE(pdlvo.ground_truth());
  double worst_pose = 0.0, worst_point = 0.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(nclt->stamps()[i].timestamp - kUtimeBase * 1e-6, pdlvo.stamps()[i].timestamp, 1e-6);
    EXPECT_EQ(nclt->stamps()[i].index, i);
    worst_pose = std::max(
        worst_pose, MaxAbs((*nclt->ground_truth())[i].T_w_b.matrix() - (*pdlvo.ground_truth())[i].T_w_b.matrix()));
    const Frame fa = nclt->ReadFrame(i), fb = pdlvo.ReadFrame(i);
    for (int c = 0; c < 5; ++c) EXPECT_EQ(cv::norm(fa.images[c], fb.images[c], cv::NORM_INF), 0.0) << i << " " << c;
    // The writer drops points outside [-100, 100] m; the others keep their order.
    std::vector<Eigen::Vector3d> expected;
    std::vector<float> expected_intensity;
    for (const pcl::PointXYZI& q : fb.scan.points) {
      const Eigen::Vector3d p = b.T_body_lidar * Eigen::Vector3d(q.x, q.y, q.z);
      if (p.cwiseAbs().maxCoeff() > 100.0) continue;
      expected.push_back(p);
      expected_intensity.push_back(std::clamp(q.intensity, 0.0f, 1.0f));
    }
    ASSERT_EQ(fa.scan.size(), expected.size());
    ASSERT_GT(fa.scan.size(), 10000u);
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const Eigen::Vector3d p(fa.scan.points[k].x, fa.scan.points[k].y, fa.scan.points[k].z);
      worst_point = std::max(worst_point, (p - expected[k]).cwiseAbs().maxCoeff());
      EXPECT_NEAR(fa.scan.points[k].intensity, expected_intensity[k], 0.5 / 255 + 1e-6);
    }
  }
  std::printf("round trip: worst pose difference %.2g, worst point coordinate difference %.2g m\n", worst_pose,
              worst_point);
  EXPECT_LT(worst_pose, 1e-6);
  EXPECT_LE(worst_point, 0.0025 + 1e-5);  // 5 mm packing: at most half a step per axis (plus float rounding)
}

TEST(NcltReader, HalvedImagesAreThePyramidLevelOfThePdlvoRendering) {
  const RenderedPair& r = Rendered();
  NcltOptions options;  // downscale 2, upright
  const NcltReader nclt(r.session, options);
  const Frame fa = nclt.ReadFrame(1), fb = r.pdlvo->ReadFrame(1);
  for (int c = 0; c < 5; ++c) {
    const PinholeCamera expected = r.pdlvo->rig().cameras[c].intrinsics.AtLevel(1);
    const PinholeCamera& K = nclt.rig().cameras[c].intrinsics;
    EXPECT_EQ(K.width, 77);
    EXPECT_EQ(K.height, 101);
    EXPECT_NEAR(K.fx, expected.fx, 1e-9);
    EXPECT_NEAR(K.cx, expected.cx, 1e-9);
    EXPECT_NEAR(K.cy, expected.cy, 1e-9);
    EXPECT_LT(cv::norm(fa.images[c], Downsample2x2(fb.images[c]), cv::NORM_INF), 1e-4) << c;
  }
  EXPECT_NE(nclt.Description().find("at 77x101 (halved, upright)"), std::string::npos) << nclt.Description();
}

// A U2D map that samples every raw pixel a quarter pixel right and half a pixel
// up (and K_cam shifted to match) resamples the image; the rig follows.
TEST(NcltReader, UndistortionResamplesAsTheMapSays) {
  const RenderedPair& r = Rendered();
  testing::TempDir tmp;
  fs::copy(fs::path(r.session).parent_path() / "cam_params", tmp.File("cam_params"), fs::copy_options::recursive);
  // Camera 1 (rig camera 0): raw image W_r x H_r = 202 x 154.
  const PinholeCamera upright = r.pdlvo->rig().cameras[0].intrinsics;
  const int W_r = upright.height, H_r = upright.width;
  tmp.Write("cam_params/U2D_Cam1_202X154.txt", ShiftMap(W_r, H_r, 0.25, -0.5));
  // Raw K: cx_r = cy_u, cy_r = W_u - 1 - cx_u (nclt_writer.h); the shift moves it by (-0.25, +0.5).
  char k_text[256];
  std::snprintf(k_text, sizeof k_text, "%.12f, 0, %.12f\n0, %.12f, %.12f\n0, 0, 1\n", upright.fy, upright.cy - 0.25,
                upright.fx, upright.width - 1 - upright.cx + 0.5);
  tmp.Write("cam_params/K_cam1.csv", k_text);
  NcltOptions options = FullSize();
  options.cameras = {1};
  options.calib_dir = tmp.File("cam_params");
  const NcltReader nclt(r.session, options);
  // Upright, the image moves by (-0.5, -0.25): reader(u, v) = pdlvo(u + 0.5, v + 0.25).
  const PinholeCamera& K = nclt.rig().cameras[0].intrinsics;
  EXPECT_NEAR(K.cx, upright.cx - 0.5, 1e-9);
  EXPECT_NEAR(K.cy, upright.cy - 0.25, 1e-9);
  const ImageF a = nclt.ReadFrame(0).images[0];
  const ImageF b = r.pdlvo->ReadFrame(0).images[0];
  std::vector<float> differences, against_unshifted;
  for (int v = 0; v + 1 < b.rows; ++v)
    for (int u = 0; u + 1 < b.cols; ++u) {
      const float expected = 0.5f * 0.75f * b(v, u) + 0.5f * 0.75f * b(v, u + 1) + 0.5f * 0.25f * b(v + 1, u) +
                             0.5f * 0.25f * b(v + 1, u + 1);
      differences.push_back(std::abs(a(v, u) - expected));
      against_unshifted.push_back(std::abs(a(v, u) - b(v, u)));
    }
  const float worst = *std::max_element(differences.begin(), differences.end());
  std::nth_element(against_unshifted.begin(), against_unshifted.begin() + against_unshifted.size() / 2,
                   against_unshifted.end());
  const float median_unshifted = against_unshifted[against_unshifted.size() / 2];
  std::printf("shifted map: worst difference to bilinear resampling %.2g; median |reader - unshifted| %.2f\n", worst,
              median_unshifted);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(median_unshifted, 0.0f);  // the shift is visible
  // Pixels that sample outside the raw image are masked: the last upright row
  // (raw column W_r - 1 + 0.25) and the last upright column (raw row -0.5).
  const cv::Mat1b& mask = nclt.rig().cameras[0].mask;
  ASSERT_FALSE(mask.empty());
  EXPECT_EQ(cv::countNonZero(mask.row(mask.rows - 1)), 0);
  EXPECT_EQ(cv::countNonZero(mask.col(mask.cols - 1)), 0);
  EXPECT_EQ(cv::countNonZero(mask), (mask.rows - 1) * (mask.cols - 1));
}

TEST(NcltReader, MissingImagesWindowAndBadInput) {
  const RenderedPair& r = Rendered();
  testing::TempDir tmp;
  const std::string session = tmp.File("2012-01-08");
  fs::copy(r.session, session, fs::copy_options::recursive);
  fs::copy(fs::path(r.session).parent_path() / "cam_params", tmp.File("cam_params"), fs::copy_options::recursive);
  fs::rename(session + "/groundtruth_campus_day.csv", session + "/groundtruth_2012-01-08.csv");
  const std::vector<std::int64_t> utimes = NcltReader(session, FullSize()).utimes();
  ASSERT_EQ(utimes.size(), 3u);

  // A missing image skips its frame, with a warning naming it.
  const std::string missing = session + "/lb3/Cam3/" + std::to_string(utimes[1]) + ".tiff";
  fs::remove(missing);
  const NcltReader skipping(session, FullSize());
  ASSERT_EQ(skipping.num_frames(), 2);
  EXPECT_EQ(skipping.stamps()[1].index, 2);
  ASSERT_EQ(skipping.Warnings().size(), 1u);
  EXPECT_NE(skipping.Warnings()[0].find("skipped 1 scan(s) without an image of every camera (first: no " + missing),
            std::string::npos)
      << skipping.Warnings()[0];
  // ... unless that camera is not used.
  NcltOptions four = FullSize();
  four.cameras = {1, 2, 4, 5};
  EXPECT_EQ(NcltReader(session, four).num_frames(), 3);

  // The utime window, and ground truth relative to the window's first frame.
  NcltOptions window = FullSize();
  window.start_utime = utimes[2];
  const NcltReader last(session, window);
  ASSERT_EQ(last.num_frames(), 1);
  EXPECT_LT(MaxAbs(last.ground_truth()->front().T_w_b.matrix() - Eigen::Matrix4d::Identity()), 1e-12);

  // Ground truth that starts late drops the earlier frames, with a warning.
  {
    std::ifstream in(session + "/groundtruth_2012-01-08.csv");
    std::string first, second, third;
    std::getline(in, first);
    std::getline(in, second);
    std::getline(in, third);
    in.close();
    std::ofstream(tmp.File("late.csv")) << third << "\n";
  }
  NcltOptions late = four;
  late.ground_truth_file = tmp.File("late.csv");
  const NcltReader from_gt(session, late);
  EXPECT_EQ(from_gt.num_frames(), 1);
  ASSERT_EQ(from_gt.Warnings().size(), 1u);
  EXPECT_NE(from_gt.Warnings()[0].find("skipped 2 frame(s) outside the time span of " + tmp.File("late.csv")),
            std::string::npos);

  // Bad input names the file.
  std::ofstream(session + "/velodyne_sync/" + std::to_string(utimes[0]) + ".bin", std::ios::app) << "x";
  EXPECT_NE(
      ErrorOf([&] { skipping.ReadFrame(0); }).find(std::to_string(utimes[0]) + ".bin: truncated velodyne_sync scan"),
      std::string::npos);
  std::ofstream(session + "/lb3/Cam1/" + std::to_string(utimes[2]) + ".tiff") << "not a tiff";
  EXPECT_NE(
      ErrorOf([&] { skipping.ReadFrame(1); }).find("Cam1/" + std::to_string(utimes[2]) + ".tiff: cannot decode image"),
      std::string::npos);
  {
    const Frame partial = skipping.ReadFrameTolerant(1);
    ASSERT_EQ(partial.faults.size(), 1u);
    EXPECT_EQ(partial.faults[0], ErrorOf([&] { skipping.ReadFrame(1); }));
    EXPECT_TRUE(partial.images[0].empty());
    EXPECT_GT(partial.scan.size(), 0u);
  }
  NcltOptions bad = FullSize();
  bad.downscale = 3;
  EXPECT_EQ(ErrorOf([&] { NcltReader n(session, bad); }), "NCLT downscale must be 1 or 2, not 3");
  bad = FullSize();
  bad.cameras = {6};
  EXPECT_EQ(ErrorOf([&] { NcltReader n(session, bad); }),
            session + ": Ladybug3 camera 6 does not exist (cameras are 0..5)");
  bad.cameras = {0};
  EXPECT_EQ(ErrorOf([&] { NcltReader n(session, bad); }), session + "/lb3/Cam0: camera folder does not exist");
  fs::remove(tmp.File("cam_params/K_cam2.csv"));
  EXPECT_EQ(ErrorOf([&] { NcltReader n(session, FullSize()); }),
            tmp.File("cam_params") + "/K_cam2.csv: intrinsics file does not exist");
  fs::remove_all(tmp.File("cam_params"));
  EXPECT_NE(ErrorOf([&] { NcltReader n(session, FullSize()); }).find(session + ": no cam_params folder"),
            std::string::npos);
}

}  // namespace
}  // namespace pdlvo
