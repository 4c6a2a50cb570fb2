#include "camera/rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "common/errors.h"
#include "io/ncamera_import.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

const std::string kNCameraFile = PDLVO_SHARED_DIR "/data/calibration/nclt_ladybug3_ncamera_downscaled.yaml";
const std::string kShippedRig = PDLVO_DATA_DIR "/rigs/nclt_ladybug3_ds2.yaml";

constexpr char kOneCameraRig[] = R"(cameras:
  - name: front
    width: 64
    height: 48
    fx: 50
    fy: 51
    cx: 31.5
    cy: 23.5
    T_body_cam: [0, 0, 1, 0.1,  -1, 0, 0, 0.2,  0, -1, 0, 0.3,  0, 0, 0, 1]
lidar:
  T_body_lidar: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 1.5,  0, 0, 0, 1]
)";

std::string ExpectInputError(const std::string& path) {
  try {
    ReadRigYaml(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(Rig, ReadsAHandWrittenFile) {
  testing::TempDir dir;
  dir.Write("rig.yaml", kOneCameraRig);
  const Rig rig = ReadRigYaml(dir.File("rig.yaml"));
  ASSERT_EQ(rig.num_cameras(), 1);
  const RigCamera& cam = rig.cameras[0];
  EXPECT_EQ(cam.name, "front");
  EXPECT_EQ(cam.intrinsics.width, 64);
  EXPECT_DOUBLE_EQ(cam.intrinsics.fy, 51);
  // The camera looks along body +x: its optical axis (z) is body x.
  const Eigen::Vector3d axis_in_body = cam.T_cam_body.inverse().linear() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((axis_in_body - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((cam.T_cam_body.inverse().translation() - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(rig.T_body_lidar.translation().z(), 1.5);
  EXPECT_TRUE(cam.mask.empty());
}

TEST(Rig, WriteReadRoundTrip) {
  PDLVO_NEEDS_SHARED_DATA("calibration/nclt_ladybug3_ncamera_downscaled.yaml");
  testing::TempDir dir;
  Rig rig = ImportNCameraYaml(kNCameraFile, {});
  rig.description = "round trip";
  rig.T_body_lidar.translation() << 0.1, -0.2, 0.3;
  WriteRigYaml(rig, dir.File("rig.yaml"));
  const Rig back = ReadRigYaml(dir.File("rig.yaml"));
  ASSERT_EQ(back.num_cameras(), rig.num_cameras());
  EXPECT_EQ(back.description, "round trip");
  for (int i = 0; i < rig.num_cameras(); ++i) {
    EXPECT_EQ(back.cameras[i].name, rig.cameras[i].name);
    EXPECT_EQ(back.cameras[i].intrinsics.fx, rig.cameras[i].intrinsics.fx);
    EXPECT_EQ(back.cameras[i].intrinsics.cy, rig.cameras[i].intrinsics.cy);
    EXPECT_LT((back.cameras[i].T_cam_body.matrix() - rig.cameras[i].T_cam_body.matrix()).norm(), 1e-14);
  }
  EXPECT_LT((back.T_body_lidar.matrix() - rig.T_body_lidar.matrix()).norm(), 1e-15);
}

TEST(Rig, MaskIsLoadedRelativeToTheRigFile) {
  testing::TempDir dir;
  cv::Mat mask(48, 64, CV_8UC1, cv::Scalar(255));
  mask(cv::Rect(0, 0, 10, 48)).setTo(0);
  std::filesystem::create_directories(dir.File("masks"));
  cv::imwrite(dir.File("masks/front.png"), mask);
  dir.Write("rig.yaml", Replace(kOneCameraRig, "    T_body_cam", "    mask: masks/front.png\n    T_body_cam"));
  const Rig rig = ReadRigYaml(dir.File("rig.yaml"));
  ASSERT_FALSE(rig.cameras[0].mask.empty());
  EXPECT_EQ(rig.cameras[0].mask.at<uint8_t>(5, 5), 0);
  EXPECT_EQ(rig.cameras[0].mask.at<uint8_t>(5, 20), 255);
}

TEST(Rig, BadInputRaisesErrorsNamingTheFileAndTheFault) {
  testing::TempDir dir;
  const std::string missing = dir.File("nothing.yaml");
  EXPECT_NE(ExpectInputError(missing).find("nothing.yaml"), std::string::npos);

  struct Case {
    std::string name, text, expected_fragment;
  };
  const std::vector<Case> cases = {
      {"unknown_key", Replace(kOneCameraRig, "    fx: 50", "    fx: 50\n    fxx: 50"), "fxx"},
      {"nan", Replace(kOneCameraRig, "fy: 51", "fy: .nan"), "fy"},
      {"nan_in_matrix", Replace(kOneCameraRig, "0, 0, 1, 0.1", "0, 0, 1, .nan"), "T_body_cam"},
      {"not_rigid", Replace(kOneCameraRig, "0, 0, 1, 0.1", "0, 0, 1.1, 0.1"), "orthonormal"},
      {"short_matrix", Replace(kOneCameraRig, "0, 0, 1, 0.1,", ""), "16"},
      {"missing_fx", Replace(kOneCameraRig, "    fx: 50\n", ""), "fx"},
      {"zero_width", Replace(kOneCameraRig, "width: 64", "width: 0"), "at least 2"},
      {"one_pixel", Replace(kOneCameraRig, "height: 48", "height: 1"), "at least 2"},
      {"reflection", Replace(kOneCameraRig, "0, -1, 0, 0.3", "0, 1, 0, 0.3"), "reflection"},
      {"duplicate", Replace(kOneCameraRig, "lidar:", std::string(kOneCameraRig).substr(8, std::string(kOneCameraRig).find("lidar:") - 8) + "lidar:"), "two cameras are named 'front'"},
      {"list_key", Replace(kOneCameraRig, "    fx: 50", "    fx: 50\n    [a]: 2"), "not a plain name"},
      {"scalar_camera", Replace(kOneCameraRig, "lidar:", "  - 5\nlidar:"), "cameras[1]"},
      {"no_lidar", Replace(kOneCameraRig, "lidar:", "lidar_typo:"), "lidar"},
      {"missing_mask", Replace(kOneCameraRig, "    T_body_cam", "    mask: nope.png\n    T_body_cam"), "nope.png"},
      {"syntax", "cameras: [\n", "YAML"},
      {"time_offset", Replace(kOneCameraRig, "    fx: 50", "    fx: 50\n    time_offset_s: 5"), "time_offset_s"},
  };
  for (const Case& c : cases) {
    dir.Write(c.name + ".yaml", c.text);
    const std::string message = ExpectInputError(dir.File(c.name + ".yaml"));
    EXPECT_NE(message.find(c.name + ".yaml"), std::string::npos) << c.name << ": " << message;
    EXPECT_NE(message.find(c.expected_fragment), std::string::npos) << c.name << ": " << message;
  }
}

TEST(Rig, TimeOffsetIsReadAndWritten) {
  testing::TempDir dir;
  dir.Write("rig.yaml", Replace(kOneCameraRig, "    fx: 50", "    fx: 50\n    time_offset_s: -0.0999"));
  Rig rig = ReadRigYaml(dir.File("rig.yaml"));
  EXPECT_EQ(rig.cameras[0].time_offset_s, -0.0999);
  WriteRigYaml(rig, dir.File("back.yaml"));
  EXPECT_EQ(ReadRigYaml(dir.File("back.yaml")).cameras[0].time_offset_s, -0.0999);
  dir.Write("plain.yaml", kOneCameraRig);
  EXPECT_EQ(ReadRigYaml(dir.File("plain.yaml")).cameras[0].time_offset_s, 0.0);
}

// A camera that fires dt after the frame time sees from T_w_b Exp(dt twist)
// T_body_cam: CaptureExtrinsics is the inverse of that, relative to the body.
TEST(Rig, CaptureExtrinsicsPlaceEachCameraAtItsTriggerTime) {
  testing::TempDir dir;
  dir.Write("rig.yaml", kOneCameraRig);
  Rig rig = ReadRigYaml(dir.File("rig.yaml"));
  rig.cameras.push_back(rig.cameras[0]);
  rig.cameras[1].name = "late";
  rig.cameras[1].time_offset_s = -0.08;
  Vector6d twist;
  twist << 9.0, 0.5, -0.2, 0.02, -0.03, 0.4;  // 9 m/s forward, turning
  const std::vector<Eigen::Isometry3d> T = CaptureExtrinsics(rig, twist);
  ASSERT_EQ(T.size(), 2u);
  EXPECT_LT((T[0].matrix() - rig.cameras[0].T_cam_body.matrix()).norm(), 1e-15);
  // T_w_cam = T_w_b Exp(dt twist) T_body_cam, with T_w_b anywhere.
  const Eigen::Isometry3d T_w_b = MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.1, -0.3, 1.2)), Eigen::Vector3d(4, 5, 6));
  const Eigen::Isometry3d T_w_cam = T_w_b * SE3Exp(-0.08 * twist) * rig.cameras[1].T_cam_body.inverse();
  EXPECT_LT((T[1].matrix() - (T_w_cam.inverse() * T_w_b).matrix()).norm(), 1e-12);
  // 9 m/s for 80 ms: the camera was 0.72 m behind.
  EXPECT_NEAR((T[1].inverse().translation() - T[0].inverse().translation()).x(), -0.72, 0.02);
  EXPECT_TRUE(CaptureExtrinsics(rig, Vector6d::Zero())[1].isApprox(rig.cameras[1].T_cam_body));
}

// The body estimated at the middle of the capture times: the cameras'
// offsets from there, and a camera's place along the motion unchanged.
TEST(Rig, OffsetsFromTheCaptureMidpointPlaceTheCamerasAlike) {
  testing::TempDir dir;
  dir.Write("rig.yaml", kOneCameraRig);
  Rig rig = ReadRigYaml(dir.File("rig.yaml"));
  EXPECT_EQ(CaptureMidpoint(rig), 0.0);
  for (double offset : {-0.0186, -0.0999, -0.05}) {
    rig.cameras.push_back(rig.cameras[0]);
    rig.cameras.back().time_offset_s = offset;
  }
  rig.cameras[0].time_offset_s = -0.03;
  const double midpoint = CaptureMidpoint(rig);
  EXPECT_NEAR(midpoint, -0.05925, 1e-15);
  const Rig from_midpoint = WithTimeOffsetsFrom(rig, midpoint);
  EXPECT_NEAR(from_midpoint.cameras[1].time_offset_s, 0.04065, 1e-15);
  EXPECT_NEAR(from_midpoint.cameras[2].time_offset_s, -0.04065, 1e-15);
  EXPECT_NEAR(CaptureMidpoint(from_midpoint), 0.0, 1e-15);
  // T_w_b(t) = T_w_b(t_mid) Exp((t - t_mid) twist): each camera is where the
  // frame-time body puts it, T_cam_mid = T_cam_frame T_frame_mid.
  Vector6d twist;
  twist << 9.0, 0.5, -0.2, 0.02, -0.03, 0.4;
  const Eigen::Isometry3d T_frame_mid = SE3Exp(midpoint * twist);
  EXPECT_LT((EstimatedToFrameTime(midpoint, twist).matrix() - T_frame_mid.inverse().matrix()).norm(), 1e-12);
  EXPECT_TRUE(EstimatedToFrameTime(0.0, twist).isApprox(Eigen::Isometry3d::Identity()));
  const std::vector<Eigen::Isometry3d> at_frame = CaptureExtrinsics(rig, twist);
  const std::vector<Eigen::Isometry3d> at_mid = CaptureExtrinsics(from_midpoint, twist);
  for (int c = 0; c < rig.num_cameras(); ++c)
    EXPECT_LT((at_mid[c].matrix() - (at_frame[c] * T_frame_mid).matrix()).norm(), 1e-12) << c;
}

TEST(Rig, MaskOfTheWrongSizeIsAnError) {
  testing::TempDir dir;
  cv::imwrite(dir.File("m.png"), cv::Mat(10, 10, CV_8UC1, cv::Scalar(255)));
  dir.Write("rig.yaml", Replace(kOneCameraRig, "    T_body_cam", "    mask: m.png\n    T_body_cam"));
  const std::string message = ExpectInputError(dir.File("rig.yaml"));
  EXPECT_NE(message.find("10x10"), std::string::npos) << message;
}

TEST(NCameraImport, ShippedNcltRigIsTheImportOfTheRealCalibration) {
  PDLVO_NEEDS_SHARED_DATA("calibration/nclt_ladybug3_ncamera_downscaled.yaml");
  NCameraImportOptions options;
  options.camera_indices = {1, 2, 3, 4, 5};
  options.name_prefix = "lb3_cam";
  const Rig imported = ImportNCameraYaml(kNCameraFile, options);
  const Rig shipped = ReadRigYaml(kShippedRig);
  ASSERT_EQ(imported.num_cameras(), 5);
  ASSERT_EQ(shipped.num_cameras(), 5);
  for (int i = 0; i < 5; ++i) {
    const RigCamera& a = imported.cameras[i];
    const RigCamera& b = shipped.cameras[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(b.intrinsics.width, 616);
    EXPECT_EQ(b.intrinsics.height, 808);
    EXPECT_DOUBLE_EQ(a.intrinsics.fx, b.intrinsics.fx);
    EXPECT_DOUBLE_EQ(a.intrinsics.fy, b.intrinsics.fy);
    EXPECT_DOUBLE_EQ(a.intrinsics.cx, b.intrinsics.cx);
    EXPECT_DOUBLE_EQ(a.intrinsics.cy, b.intrinsics.cy);
    EXPECT_LT((a.T_cam_body.matrix() - b.T_cam_body.matrix()).norm(), 1e-12);
  }
  EXPECT_LT((shipped.T_body_lidar.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
  // Numbers straight from the file: camera 1 has fx 210.8078022031663 and
  // T_B_C translation (0.0977673, 0.2347971, -0.5332863).
  EXPECT_DOUBLE_EQ(shipped.cameras[0].intrinsics.fx, 210.8078022031663);
  const Eigen::Vector3d t_body_cam1 = shipped.cameras[0].T_cam_body.inverse().translation();
  EXPECT_LT((t_body_cam1 - Eigen::Vector3d(0.09776733477123381, 0.2347971347540049, -0.5332862564938438)).norm(),
            1e-7);
}

TEST(NCameraImport, HorizontalCamerasLookAroundTheHorizon72DegreesApart) {
  const Rig rig = ReadRigYaml(kShippedRig);
  std::vector<double> azimuths;
  for (const RigCamera& cam : rig.cameras) {
    const Eigen::Vector3d axis = cam.T_cam_body.inverse().linear() * Eigen::Vector3d::UnitZ();
    EXPECT_LT(std::abs(axis.z()), std::sin(3.0 * M_PI / 180.0)) << cam.name << " is not horizontal";
    azimuths.push_back(std::atan2(axis.y(), axis.x()));
  }
  // Camera 5 (the last) looks forward along body +x.
  EXPECT_LT(std::abs(azimuths[4]), 3.0 * M_PI / 180.0);
  for (int i = 0; i < 5; ++i) {
    double gap = std::abs(azimuths[(i + 1) % 5] - azimuths[i]);
    gap = std::min(gap, 2 * M_PI - gap);
    EXPECT_NEAR(gap * 180.0 / M_PI, 72.0, 4.0) << "between cameras " << i << " and " << (i + 1) % 5;
  }
}

TEST(NCameraImport, BadInputIsAnErrorNamingTheFile) {
  PDLVO_NEEDS_SHARED_DATA("calibration/nclt_ladybug3_ncamera_downscaled.yaml");
  auto message_of = [](const std::string& path, const NCameraImportOptions& options) {
    try {
      ImportNCameraYaml(path, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  NCameraImportOptions options;
  options.camera_indices = {7};
  EXPECT_NE(message_of(kNCameraFile, options).find("nclt_ladybug3_ncamera_downscaled.yaml: camera index 7"),
            std::string::npos);
  options.camera_indices = {1, 1};
  EXPECT_NE(message_of(kNCameraFile, options).find("listed twice"), std::string::npos);
  EXPECT_NE(message_of("/nonexistent/ncamera.yaml", {}).find("/nonexistent/ncamera.yaml"), std::string::npos);
  testing::TempDir dir;
  EXPECT_NE(message_of(dir.path(), {}).find("not a regular file"), std::string::npos);
  const std::vector<std::string> malformed = {
      "just a scalar\n",
      "cameras:\n  - camera: 5\n",
      "cameras:\n  - camera: {type: [a]}\n",
      "cameras:\n  - camera: {type: pinhole, distortion: 7, image_width: 10, image_height: 10}\n",
      "cameras:\n  - camera: {type: pinhole, image_width: x, image_height: 10}\n",
      "cameras:\n  - camera: {type: pinhole, image_width: 10, image_height: 10, intrinsics: {rows: 4, cols: 1, "
      "data: [1, 1, 5, 5]}}\n    T_B_C: 3\n",
  };
  for (std::size_t i = 0; i < malformed.size(); ++i) {
    const std::string name = "bad" + std::to_string(i) + ".yaml";
    dir.Write(name, malformed[i]);
    EXPECT_NE(message_of(dir.File(name), {}).find(name + ": "), std::string::npos) << malformed[i];
  }
}

}  // namespace
}  // namespace pdlvo
