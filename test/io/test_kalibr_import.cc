#include "io/kalibr_import.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <cstdlib>
#include <string>

#include "camera/undistortion.h"
#include "common/errors.h"
#include "io/sequence.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::TempDir;

// Kalibr's 4x4 layout: a list of 4 rows.
std::string KalibrMatrix(const Eigen::Isometry3d& T) {
  std::string text;
  char row[200];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(row, sizeof row, "  - [%.17g, %.17g, %.17g, %.17g]\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
    text += row;
  }
  return text;
}

Eigen::Isometry3d Transform(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

const Eigen::Isometry3d kT_c1_c0 = Transform(0.01, {0.3, 1, 0.2}, {-0.11, 0.0004, -0.0003});
const Eigen::Isometry3d kT_c2_c1 = Transform(1.2, {0, 1, 0}, {-0.05, 0.01, -0.08});

// A camchain as kalibr_calibrate_cameras writes it (intrinsics and radtan
// coefficients of the example in Kalibr's documentation, a stereo VI-sensor
// at 752x480; cam2 an equidistant fisheye).
std::string Camchain() {
  return "cam0:\n"
         "  camera_model: pinhole\n"
         "  intrinsics: [461.629, 460.152, 362.680, 246.049]\n"
         "  distortion_model: radtan\n"
         "  distortion_coeffs: [-0.27695497, 0.06712482, 0.00087538, 0.00011556]\n"
         "  T_cam_imu:\n" + KalibrMatrix(Eigen::Isometry3d::Identity()) +
         "  timeshift_cam_imu: -8.121e-05\n"
         "  cam_overlaps: [1]\n"
         "  rostopic: /cam0/image_raw\n"
         "  resolution: [752, 480]\n"
         "cam1:\n"
         "  camera_model: pinhole\n"
         "  intrinsics: [460.731, 459.328, 365.302, 248.211]\n"
         "  distortion_model: radtan\n"
         "  distortion_coeffs: [-0.27833925, 0.06995047, 0.00036658, 0.00034244]\n"
         "  T_cn_cnm1:\n" + KalibrMatrix(kT_c1_c0) +
         "  cam_overlaps: [0]\n"
         "  rostopic: /cam1/image_raw\n"
         "  resolution: [752, 480]\n"
         "cam2:\n"
         "  camera_model: pinhole\n"
         "  intrinsics: [350.1, 349.7, 375.4, 241.3]\n"
         "  distortion_model: equidistant\n"
         "  distortion_coeffs: [-0.0117, 0.0051, -0.0042, 0.0009]\n"
         "  T_cn_cnm1:\n" + KalibrMatrix(kT_c2_c1) +
         "  rostopic: /cam2/image_raw\n"
         "  resolution: [752, 480]\n";
}

const Eigen::Isometry3d kT_cam0_lidar = Transform(M_PI / 2, {1, -1, 1}, {0.05, -0.1, -0.2});

Rig Import(const TempDir& dir, const std::string& text) {
  dir.Write("camchain.yaml", text);
  KalibrImportOptions options;
  options.T_cam0_lidar = kT_cam0_lidar;
  return ImportKalibrCamchain(dir.File("camchain.yaml"), options);
}

void ExpectSameTransform(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tolerance) {
  EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), tolerance) << a.matrix() << "\n vs \n" << b.matrix();
}

TEST(KalibrImport, ComposesTheChainWithCam0AsBody) {
  TempDir dir;
  const Rig rig = Import(dir, Camchain());
  ASSERT_EQ(rig.num_cameras(), 3);
  EXPECT_EQ(rig.cameras[2].name, "cam2");
  ExpectSameTransform(rig.cameras[0].T_cam_body, Eigen::Isometry3d::Identity(), 1e-15);
  ExpectSameTransform(rig.cameras[1].T_cam_body, kT_c1_c0, 1e-12);
  ExpectSameTransform(rig.cameras[2].T_cam_body, kT_c2_c1 * kT_c1_c0, 1e-12);
  ExpectSameTransform(rig.T_body_lidar, kT_cam0_lidar, 1e-12);
  ASSERT_TRUE(rig.cameras[1].distortion);
  EXPECT_EQ(rig.cameras[1].distortion->model, LensDistortion::Model::kRadtan);
  EXPECT_EQ(rig.cameras[1].distortion->coefficients[3], 0.00034244);
  EXPECT_EQ(rig.cameras[1].distortion->cx, 365.302);
  EXPECT_EQ(rig.cameras[2].distortion->model, LensDistortion::Model::kEquidistant);
  EXPECT_EQ(rig.cameras[0].intrinsics.width, 752);
  EXPECT_EQ(rig.cameras[0].intrinsics.height, 480);
  // Barrel distortion (k1 < 0): the raw image spans a wider field than a pinhole of its focal length,
  // so the largest all-valid pinhole of the same size has a shorter one.
  EXPECT_LT(rig.cameras[0].intrinsics.fx, 461.629);
  EXPECT_GT(rig.cameras[0].intrinsics.fx, 300.0);
}

TEST(KalibrImport, RigYamlRoundTripKeepsChainAndDistortion) {
  TempDir dir;
  const Rig rig = Import(dir, Camchain());
  WriteRigYaml(rig, dir.File("rig.yaml"));
  const Rig back = ReadRigYaml(dir.File("rig.yaml"));
  ASSERT_EQ(back.num_cameras(), 3);
  for (int c = 0; c < 3; ++c) {
    ExpectSameTransform(back.cameras[c].T_cam_body, rig.cameras[c].T_cam_body, 1e-12);
    EXPECT_EQ(back.cameras[c].intrinsics.fx, rig.cameras[c].intrinsics.fx);
    EXPECT_EQ(back.cameras[c].intrinsics.cy, rig.cameras[c].intrinsics.cy);
    ASSERT_TRUE(back.cameras[c].distortion);
    EXPECT_EQ(back.cameras[c].distortion->model, rig.cameras[c].distortion->model);
    EXPECT_EQ(back.cameras[c].distortion->coefficients, rig.cameras[c].distortion->coefficients);
    EXPECT_EQ(back.cameras[c].distortion->fy, rig.cameras[c].distortion->fy);
  }
  // The chain comes back out of the written body-frame extrinsics.
  ExpectSameTransform(back.cameras[2].T_cam_body * back.cameras[1].T_cam_body.inverse(), kT_c2_c1, 1e-12);
  ExpectSameTransform(back.T_body_lidar, kT_cam0_lidar, 1e-12);
}

// A point projected through the distortion (cv::projectPoints) lands, after the
// reader's map, where the pinhole camera projects it.
void ExpectMapInvertsDistortion(const RigCamera& camera) {
  const PinholeCamera& K = camera.intrinsics;
  const LensDistortion& d = *camera.distortion;
  const UndistortionMap map = MakeUndistortionMap(K, d);
  const cv::Matx33d raw_K(d.fx, 0, d.cx, 0, d.fy, d.cy, 0, 0, 1);
  const cv::Vec4d D(d.coefficients[0], d.coefficients[1], d.coefficients[2], d.coefficients[3]);
  double worst = 0.0;
  int checked = 0;
  for (int v = 0; v < K.height; v += 23) {
    for (int u = 0; u < K.width; u += 29) {
      // The ray of pinhole pixel (u, v), at 3 m.
      const Eigen::Vector3d p = K.Unproject(Eigen::Vector2d(u, v), 3.0);
      std::vector<cv::Point3d> object{{p.x(), p.y(), p.z()}};
      std::vector<cv::Point2d> raw;
      if (d.model == LensDistortion::Model::kEquidistant) {
        cv::fisheye::projectPoints(object, raw, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), raw_K, D);
      } else {
        cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), raw_K, D, raw);
      }
      const double dx = map.map_x.at<float>(v, u) - raw[0].x, dy = map.map_y.at<float>(v, u) - raw[0].y;
      worst = std::max(worst, std::hypot(dx, dy));
      // alpha 0 / balance 0: every pinhole pixel has a source inside the raw image (OpenCV finds the
      // crop on a sparse grid of the border, hence half a pixel of slack).
      EXPECT_GE(raw[0].x, -1.0);
      EXPECT_LE(raw[0].x, K.width);
      EXPECT_GE(raw[0].y, -1.0);
      EXPECT_LE(raw[0].y, K.height);
      ++checked;
    }
  }
  std::printf("%s: %d points, largest map error %.4f px\n", camera.name.c_str(), checked, worst);
  EXPECT_LT(worst, 0.05);
}

TEST(KalibrImport, UndistortionMapInvertsRadtanAndEquidistant) {
  TempDir dir;
  const Rig rig = Import(dir, Camchain());
  ExpectMapInvertsDistortion(rig.cameras[0]);
  ExpectMapInvertsDistortion(rig.cameras[2]);
}

TEST(KalibrImport, SequenceReaderUndistortsImages) {
  TempDir dir;
  Rig rig = Import(dir, Camchain());
  rig.cameras.resize(1);
  Frame frame;
  ImageF raw(480, 752);
  for (int v = 0; v < raw.rows; ++v)
    for (int u = 0; u < raw.cols; ++u) raw(v, u) = static_cast<float>(127.5 + 100.0 * std::sin(u * 0.05) * std::cos(v * 0.07));
  raw = ToFloat(ToGray8(raw));
  frame.images.push_back(raw);
  frame.scan.points.push_back(pcl::PointXYZI(1.0f));
  SequenceWriter(dir.File("seq"), rig).WriteFrame(frame);
  const SequenceReader reader(dir.File("seq"));
  const ImageF read = reader.ReadFrame(0).images[0];
  const ImageF expected = Undistort(raw, MakeUndistortionMap(rig.cameras[0].intrinsics, *rig.cameras[0].distortion));
  EXPECT_EQ(cv::norm(read, expected, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(read, raw, cv::NORM_INF), 50.0);
}

void ExpectImportError(const std::string& text, const std::string& needle) {
  TempDir dir;
  try {
    Import(dir, text);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(dir.File("camchain.yaml"), 0), 0u) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(KalibrImport, RejectsWhatItCannotRepresent) {
  std::string text = Camchain();
  ExpectImportError(std::string(text).replace(text.find("radtan"), 6, "fov"), "'fov'");
  ExpectImportError(std::string(text).replace(text.find("pinhole"), 7, "omni"), "camera_model");
  ExpectImportError(std::string(text).replace(text.find("cam1:"), 5, "cam3:"), "cam3");
  ExpectImportError(std::string(text).replace(text.find("rostopic: /cam0"), 8, "rostopik"), "rostopik");
  ExpectImportError(std::string(text).replace(text.find("[-0.27695497, "), 14, "["), "4 numbers");
  ExpectImportError("cam1:\n  camera_model: pinhole\n", "no camera 'cam0'");
}

TEST(KalibrImport, RigYamlRejectsABadDistortion) {
  TempDir dir;
  WriteRigYaml(Import(dir, Camchain()), dir.File("rig.yaml"));
  std::ifstream in(dir.File("rig.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  dir.Write("bad.yaml", std::string(text).replace(text.find("model: radtan"), 13, "model: fov"));
  EXPECT_THROW(ReadRigYaml(dir.File("bad.yaml")), InputError);
  dir.Write("bad2.yaml", std::string(text).replace(text.find("coefficients"), 12, "coeffs"));
  EXPECT_THROW(ReadRigYaml(dir.File("bad2.yaml")), InputError);
}

TEST(KalibrImport, ToolTakesTheLidarExtrinsicInlineOrFromAFile) {
  TempDir dir;
  dir.Write("camchain.yaml", Camchain());
  dir.Write("T.txt", "0 0 1 0.1\n-1 0 0 0\n0 -1 0 -0.2\n0 0 0 1\n");
  const std::string tool = std::string(PDLVO_BIN_DIR) + "/pdlvo_import_rig --kalibr=" + dir.File("camchain.yaml");
  for (const std::string& lidar : {dir.File("T.txt"), std::string("'0,0,1,0.1, -1,0,0,0, 0,-1,0,-0.2, 0,0,0,1'")}) {
    const std::string command =
        tool + " --T_cam0_lidar=" + lidar + " --out=" + dir.File("rig.yaml") + " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const Rig rig = ReadRigYaml(dir.File("rig.yaml"));
    EXPECT_NEAR(rig.T_body_lidar(0, 2), 1.0, 1e-15);
    EXPECT_NEAR(rig.T_body_lidar(2, 3), -0.2, 1e-15);
  }
  const std::string bad = tool + " --T_cam0_lidar='1 2 x' --out=" + dir.File("r.yaml") + " 2> " + dir.File("err");
  const int status = std::system(bad.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1);
}

}  // namespace
}  // namespace pdlvo
