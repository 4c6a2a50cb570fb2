// The KITTI raw reader on byte-level fixtures written here and on the real
// 78-frame drive in ../shared/data/kitti_2011_09_26_sfnd.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/errors.h"
#include "io/kitti_calibration.h"
#include "io/kitti_oxts.h"
#include "io/kitti_raw_reader.h"
#include "io/open_dataset.h"
#include "testing/input_error.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;

const std::string kRealDrive = PDLVO_SHARED_DIR "/data/kitti_2011_09_26_sfnd";

using testing::ErrorOf;

// float32 little-endian, byte by byte (independent of the host's order).
std::string LittleEndian(float value) {
  std::uint32_t bits;
  std::memcpy(&bits, &value, 4);
  std::string bytes(4, '\0');
  for (int b = 0; b < 4; ++b) bytes[b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  return bytes;
}

std::string Records(const std::vector<std::array<float, 4>>& records) {
  std::string bytes;
  for (const auto& r : records)
    for (float v : r) bytes += LittleEndian(v);
  return bytes;
}

// Every number after "key:" of a KITTI calibration file, read here on its own.
std::vector<double> CalibNumbers(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::istringstream values(line.substr(key.size() + 1));
    std::vector<double> out;
    for (double v; values >> v;) out.push_back(v);
    return out;
  }
  ADD_FAILURE() << "no " << key << " in " << path;
  return {};
}

// P_rect * R_rect_00 * [R|T] as one 3x4 matrix, from the files' numbers.
Eigen::Matrix<double, 3, 4> DevkitProjection(const std::string& calib_dir, int k) {
  const std::vector<double> p = CalibNumbers(calib_dir + "/calib_cam_to_cam.txt", "P_rect_0" + std::to_string(k));
  const std::vector<double> rr = CalibNumbers(calib_dir + "/calib_cam_to_cam.txt", "R_rect_00");
  const std::vector<double> r = CalibNumbers(calib_dir + "/calib_velo_to_cam.txt", "R");
  const std::vector<double> t = CalibNumbers(calib_dir + "/calib_velo_to_cam.txt", "T");
  Eigen::Matrix<double, 3, 4> P;
  Eigen::Matrix4d R_rect = Eigen::Matrix4d::Identity(), RT = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) P(i, j) = p.at(4 * i + j);
    for (int j = 0; j < 3; ++j) {
      R_rect(i, j) = rr.at(3 * i + j);
      RT(i, j) = r.at(3 * i + j);
    }
    RT(i, 3) = t.at(i);
  }
  return P * R_rect * RT;
}

// A drive folder inside a date folder that holds the calibration, as KITTI
// ships them: cameras 0 (gray) and 2 (colour), 8x6 pixels, 3 frames.
struct FixtureDrive {
  testing::TempDir tmp;
  std::string date, drive;

  FixtureDrive() {
    date = tmp.File("2011_09_26");
    drive = date + "/2011_09_26_drive_0001_sync";
    tmp.Write("2011_09_26/calib_cam_to_cam.txt",
              "calib_time: 09-Jan-2012 13:57:47\n"
              "corner_dist: 9.950000e-02\n"
              "S_rect_00: 8.000000e+00 6.000000e+00\n"
              "R_rect_00: 1 0 0 0 0.6 -0.8 0 0.8 0.6\n"
              "P_rect_00: 700 0 3.5 0 0 710 2.5 0 0 0 1 0\n"
              "S_rect_02: 8.000000e+00 6.000000e+00\n"
              "P_rect_02: 700 0 3.5 70 0 710 2.5 1.4 0 0 1 0.002\n");
    tmp.Write("2011_09_26/calib_velo_to_cam.txt",
              "calib_time: 15-Mar-2012 11:37:16\nR: 0 -1 0 0 0 -1 1 0 0\nT: 0.1 -0.2 -0.3\n"
              "delta_f: 0 0\ndelta_c: 0 0\n");
    for (int i = 0; i < 3; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%010d", i);
      cv::Mat1b gray(6, 8, static_cast<uchar>(10 * i));
      fs::create_directories(drive + "/image_00/data");
      fs::create_directories(drive + "/image_02/data");
      cv::imwrite(drive + "/image_00/data/" + name + ".png", gray);
      cv::Mat3b colour(6, 8, cv::Vec3b(static_cast<uchar>(20 + i), 100, 200));  // B, G, R
      cv::imwrite(drive + "/image_02/data/" + name + ".png", colour);
      tmp.Write("2011_09_26/2011_09_26_drive_0001_sync/velodyne_points/data/" + std::string(name) + ".bin",
                Records({{1.0f * i, 2.0f, 3.0f, 0.5f}}));
    }
  }
};

TEST(KittiVelodyne, BinDecodesKnownFloatsToMetres) {
  testing::TempDir tmp;
  tmp.Write("scan.bin",
            Records({{1.5f, -2.25f, 0.125f, 0.5f}, {100.0f, 0.0f, -3.75f, 1.0f}, {-0.001f, 1e-3f, 7.0f, 0.0f}}));
  const LidarScan scan = ReadKittiVelodyneBin(tmp.File("scan.bin"));
  ASSERT_EQ(scan.size(), 3u);
  EXPECT_FALSE(scan.has_time());
  EXPECT_EQ(scan.points[0].x, 1.5f);
  EXPECT_EQ(scan.points[0].y, -2.25f);
  EXPECT_EQ(scan.points[0].z, 0.125f);
  EXPECT_EQ(scan.points[0].intensity, 0.5f);
  EXPECT_EQ(scan.points[1].x, 100.0f);
  EXPECT_EQ(scan.points[1].z, -3.75f);
  EXPECT_EQ(scan.points[2].x, -0.001f);
  EXPECT_EQ(scan.points[2].intensity, 0.0f);
  tmp.Write("empty.bin", "");
  EXPECT_EQ(ReadKittiVelodyneBin(tmp.File("empty.bin")).size(), 0u);
}

TEST(KittiVelodyne, TruncatedMissingOrNonFiniteBinNamesTheFile) {
  testing::TempDir tmp;
  tmp.Write("short.bin", Records({{1, 2, 3, 4}}).substr(0, 13));
  std::string error = ErrorOf([&] { ReadKittiVelodyneBin(tmp.File("short.bin")); });
  EXPECT_EQ(error.find(tmp.File("short.bin") + ": truncated KITTI scan: 13 bytes"), 0u) << error;
  error = ErrorOf([&] { ReadKittiVelodyneBin(tmp.File("none.bin")); });
  EXPECT_EQ(error, tmp.File("none.bin") + ": scan file does not exist");
  tmp.Write("nan.bin", Records({{1, 2, 3, 4}, {1, std::nanf(""), 3, 4}}));
  error = ErrorOf([&] { ReadKittiVelodyneBin(tmp.File("nan.bin")); });
  EXPECT_EQ(error, tmp.File("nan.bin") + ": non-finite value in record 1");
}

TEST(KittiCalibration, TinyCalibPairGivesTheExpectedPinholeAndExtrinsic) {
  FixtureDrive fixture;
  const KittiCalibFile cam_to_cam(fixture.date + "/calib_cam_to_cam.txt");
  const Eigen::Isometry3d T_cam0_velo = KittiRigidTransform(KittiCalibFile(fixture.date + "/calib_velo_to_cam.txt"));
  const KittiRectifiedCamera camera = ReadKittiRectifiedCamera(cam_to_cam, 2, T_cam0_velo);
  EXPECT_EQ(camera.intrinsics.width, 8);
  EXPECT_EQ(camera.intrinsics.height, 6);
  EXPECT_EQ(camera.intrinsics.fx, 700.0);
  EXPECT_EQ(camera.intrinsics.fy, 710.0);
  EXPECT_EQ(camera.intrinsics.cx, 3.5);
  EXPECT_EQ(camera.intrinsics.cy, 2.5);
  // t = K^-1 P(:, 3): t_z = 0.002, t_y = (1.4 - 2.5 t_z) / 710, t_x = (70 - 3.5 t_z) / 700.
  Eigen::Matrix4d expected;
  const double tz = 0.002, ty = (1.4 - 2.5 * tz) / 710.0, tx = (70.0 - 3.5 * tz) / 700.0;
  // R_rect * R_velo: R_velo maps x_velo -> z_cam, y_velo -> -x_cam, z_velo -> -y_cam.
  const Eigen::Matrix3d R_rect = (Eigen::Matrix3d() << 1, 0, 0, 0, 0.6, -0.8, 0, 0.8, 0.6).finished();
  const Eigen::Matrix3d R_velo = (Eigen::Matrix3d() << 0, -1, 0, 0, 0, -1, 1, 0, 0).finished();
  expected.setIdentity();
  expected.topLeftCorner<3, 3>() = R_rect * R_velo;
  expected.topRightCorner<3, 1>() = R_rect * Eigen::Vector3d(0.1, -0.2, -0.3) + Eigen::Vector3d(tx, ty, tz);
  EXPECT_LT((camera.T_cam_velo.matrix() - expected).cwiseAbs().maxCoeff(), 1e-15) << camera.T_cam_velo.matrix();

  // The rig projects where P_rect_02 * R_rect_00 * [R|T] does.
  const Eigen::Matrix<double, 3, 4> P = DevkitProjection(fixture.date, 2);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(10, 0.5, -0.2), Eigen::Vector3d(4, -1, 1), Eigen::Vector3d(30, 3, 2)}) {
    const Eigen::Vector3d h = P * x.homogeneous();
    const Eigen::Vector2d rig_pixel = camera.intrinsics.Project(Eigen::Vector3d(camera.T_cam_velo * x));
    EXPECT_LT((rig_pixel - h.head<2>() / h.z()).norm(), 1e-9);
  }
}

TEST(KittiCalibration, BadCalibrationNamesTheFileAndTheKey) {
  testing::TempDir tmp;
  tmp.Write("c.txt", "P_rect_02: 700 0 3.5 70 0 710 2.5 1.4 0 0 1\nR_rect_00: 1 0 0 0 1 0 0 0 1\n");
  const KittiCalibFile file(tmp.File("c.txt"));
  EXPECT_EQ(ErrorOf([&] { ReadKittiRectifiedCamera(file, 2, Eigen::Isometry3d::Identity()); }),
            tmp.File("c.txt") + ": 'P_rect_02' has 11 numbers, expected 12");
  EXPECT_EQ(ErrorOf([&] { ReadKittiRectifiedCamera(file, 3, Eigen::Isometry3d::Identity()); }),
            tmp.File("c.txt") + ": no 'P_rect_03'");
  tmp.Write("skew.txt", "P_rect_02: 700 1 3.5 70 0 710 2.5 1.4 0 0 1 0\nR_rect_00: 1 0 0 0 1 0 0 0 1\n");
  EXPECT_NE(ErrorOf([&] {
              ReadKittiRectifiedCamera(KittiCalibFile(tmp.File("skew.txt")), 2, Eigen::Isometry3d::Identity());
            }).find("skew.txt: 'P_rect_02' is not [K | K t]"),
            std::string::npos);
  tmp.Write("rot.txt", "R: 1 0 0 0 1 0 0 0 1.01\nT: 0 0 0\n");
  EXPECT_NE(
      ErrorOf([&] { KittiRigidTransform(KittiCalibFile(tmp.File("rot.txt"))); }).find("rot.txt: 'R' is not a rotation"),
      std::string::npos);
  tmp.Write("word.txt", "R: 1 0 0 0 1 0 0 0 one\nT: 0 0 0\n");
  EXPECT_EQ(ErrorOf([&] { KittiRigidTransform(KittiCalibFile(tmp.File("word.txt"))); }),
            tmp.File("word.txt") + ": 'R': 'one' is not a finite number");
  tmp.Write("noline.txt", "R 1 0 0\n");
  EXPECT_EQ(ErrorOf([&] { KittiCalibFile f(tmp.File("noline.txt")); }),
            tmp.File("noline.txt") + ": line 1: expected 'key: values', got 'R 1 0 0'");
  EXPECT_EQ(ErrorOf([&] { KittiCalibFile f(tmp.File("none.txt")); }),
            tmp.File("none.txt") + ": calibration file does not exist");
}

TEST(KittiTimestamps, ParsesKittiClockTimes) {
  // 2011-09-26 13:02:25 UTC is 1317042145 s after the epoch.
  EXPECT_NEAR(ParseKittiTimestamp("2011-09-26 13:02:25.964389445", ""), 1317042145.964389445, 1e-6);
  EXPECT_EQ(ParseKittiTimestamp("2000-02-29 00:00:00", ""), 951782400.0);
  EXPECT_EQ(ParseKittiTimestamp("2000-02-29 00:00:00.5 \r", ""), 951782400.5);
  for (const std::string bad : {"2011-09-26", "2011-09-26 13:02:25.", "2011-13-26 13:02:25.1", "2011-09-26 13:02:25.1x",
                                "2011/09/26 13:02:25.1", "1317042145.96"})
    EXPECT_THROW(ParseKittiTimestamp(bad, "f: "), InputError) << bad;
  testing::TempDir tmp;
  tmp.Write("t.txt", "2011-09-26 13:02:25.964389445\n2011-09-26 13:02:26.068\n2011-09-26 13:02:26.0\n");
  EXPECT_EQ(ErrorOf([&] { ReadKittiTimestamps(tmp.File("t.txt")); }),
            tmp.File("t.txt") + ": line 3: time does not increase");
  tmp.Write("u.txt", "2011-09-26 13:02:25.964389445\nyesterday\n");
  EXPECT_NE(
      ErrorOf([&] { ReadKittiTimestamps(tmp.File("u.txt")); }).find(tmp.File("u.txt") + ": line 2: expected a time"),
      std::string::npos);
}

TEST(KittiOxts, DevkitMercatorPoses) {
  testing::TempDir tmp;
  auto packet = [](double lat, double lon, double alt, double roll, double pitch, double yaw) {
    std::ostringstream line;
    line.precision(17);
    line << lat << " " << lon << " " << alt << " " << roll << " " << pitch << " " << yaw;
    for (int i = 6; i < 30; ++i) line << " " << (i < 25 ? 0.1 * i : 4.0);
    return line.str() + "\n";
  };
  tmp.Write("0.txt", packet(49.0, 8.4, 110.0, 0.0, 0.0, 0.0));
  tmp.Write("1.txt", packet(49.0001, 8.4, 111.0, 0.0, 0.0, M_PI / 2));
  const std::vector<Eigen::Isometry3d> poses =
      OxtsImuPoses({ReadOxtsPacket(tmp.File("0.txt")), ReadOxtsPacket(tmp.File("1.txt"))});
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_LT((poses[0].matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  // North = Mercator y: s * r * (ln tan((90 + lat1) pi / 360) - ln tan((90 + lat0) pi / 360)), about 11.1 m.
  const double s = std::cos(49.0 * M_PI / 180.0), r = 6378137.0;
  const double north =
      s * r * (std::log(std::tan((90 + 49.0001) * M_PI / 360)) - std::log(std::tan((90 + 49.0) * M_PI / 360)));
  EXPECT_NEAR(north, 11.12, 0.02);
  EXPECT_NEAR(poses[1].translation().x(), 0.0, 1e-6);
  EXPECT_NEAR(poses[1].translation().y(), north, 1e-6);
  EXPECT_NEAR(poses[1].translation().z(), 1.0, 1e-9);
  // Yaw 90 degrees: the IMU's x axis points north (world y).
  EXPECT_LT((poses[1].linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  tmp.Write("short.txt", "49.0 8.4 110 0 0\n");
  EXPECT_EQ(ErrorOf([&] { ReadOxtsPacket(tmp.File("short.txt")); }),
            tmp.File("short.txt") + ": expected 30 numbers (an OXTS packet), found 5");
}

TEST(KittiRawReader, FixtureDriveGivesRigTimesAndImages) {
  FixtureDrive fixture;
  const KittiRawReader reader(fixture.drive, {});
  ASSERT_EQ(reader.num_frames(), 3);
  ASSERT_EQ(reader.rig().num_cameras(), 2);
  EXPECT_EQ(reader.rig().cameras[0].name, "image_00");
  EXPECT_EQ(reader.rig().cameras[1].name, "image_02");
  EXPECT_TRUE(reader.rig().T_body_lidar.matrix().isIdentity());
  EXPECT_FALSE(reader.ground_truth());
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(reader.stamps()[i].index, i);
    EXPECT_NEAR(reader.stamps()[i].timestamp, 0.1 * i, 1e-12);
  }
  ASSERT_EQ(reader.Warnings().size(), 1u);
  EXPECT_NE(reader.Warnings()[0].find("10 Hz"), std::string::npos);
  const Frame frame = reader.ReadFrame(2);
  EXPECT_EQ(frame.images[0](3, 3), 20.0f);
  // Colour -> gray as OpenCV weighs it: 0.299 R + 0.587 G + 0.114 B.
  EXPECT_NEAR(frame.images[1](3, 3), 0.299 * 200 + 0.587 * 100 + 0.114 * 22, 0.5);
  ASSERT_EQ(frame.scan.size(), 1u);
  EXPECT_EQ(frame.scan.points[0].x, 2.0f);

  // Only camera 2, with timestamps.txt.
  std::ofstream(fixture.drive + "/image_02/timestamps.txt")
      << "2011-09-26 13:02:25.964389445\n2011-09-26 13:02:26.068\n2011-09-26 13:02:26.172\n";
  KittiOptions options;
  options.cameras = {2};
  const KittiRawReader camera2(fixture.drive, options);
  ASSERT_EQ(camera2.rig().num_cameras(), 1);
  EXPECT_EQ(camera2.rig().cameras[0].name, "image_02");
  EXPECT_NEAR(camera2.stamps()[2].timestamp - camera2.stamps()[0].timestamp, 0.172 - 0.964389445 + 1.0, 1e-6);
  EXPECT_TRUE(camera2.Warnings().empty());
  EXPECT_NE(camera2.Description().find("times image_02/timestamps.txt"), std::string::npos) << camera2.Description();

  // OpenDataset recognises the layout.
  EXPECT_EQ(DetectDatasetFormat(fixture.drive), DatasetFormat::kKitti);
  DatasetOptions open_options;
  open_options.kitti.cameras = {0};
  EXPECT_EQ(OpenDataset(fixture.drive, DatasetFormat::kAuto, open_options)->rig().cameras[0].name, "image_00");
}

TEST(KittiRawReader, OxtsGiveTheVelodynePoseRelativeToTheFirstFrame) {
  FixtureDrive fixture;
  const std::string oxts = fixture.drive + "/oxts/data/";
  fs::create_directories(oxts);
  const double lats[3] = {49.0, 49.00001, 49.00002};
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%010d.txt", i);
    std::ofstream out(oxts + name);
    out.precision(17);
    out << lats[i] << " 8.4 110 0 0 " << 0.1 * i;
    for (int k = 6; k < 30; ++k) out << " 0";
    out << "\n";
  }
  EXPECT_EQ(ErrorOf([&] { KittiRawReader reader(fixture.drive, {}); }),
            fixture.date + "/calib_imu_to_velo.txt: does not exist, and the ground truth in oxts/ needs it");
  // IMU 0.8 m behind and 0.3 m below the Velodyne, same axes but a small yaw.
  std::ofstream(fixture.date + "/calib_imu_to_velo.txt")
      << "R: 0.99500416527802582 -0.099833416646828155 0 0.099833416646828155 0.99500416527802582 0 0 0 1\n"
         "T: -0.8 0 -0.3\n";
  const KittiRawReader reader(fixture.drive, {});
  ASSERT_TRUE(reader.ground_truth());
  const Trajectory& gt = *reader.ground_truth();
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_LT((gt[0].T_w_b.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  const Eigen::Isometry3d T_velo_imu =
      MakeIsometry(Eigen::Matrix3d(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(-0.8, 0, -0.3));
  for (int i = 1; i < 3; ++i) {
    OxtsPacket first, packet;
    first.lat_deg = 49.0;
    packet.lat_deg = lats[i];
    first.lon_deg = packet.lon_deg = 8.4;
    first.alt_m = packet.alt_m = 110.0;
    packet.yaw = 0.1 * i;
    const Eigen::Isometry3d T_imu0_imu = OxtsImuPoses({first, packet})[1];
    const Eigen::Isometry3d expected = T_velo_imu * T_imu0_imu * T_velo_imu.inverse();
    EXPECT_LT((gt[i].T_w_b.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-9) << i;
    EXPECT_EQ(gt[i].t, reader.stamps()[i].timestamp);
  }
}

TEST(KittiRawReader, WithoutSRectTheFirstImageGivesTheSize) {
  FixtureDrive fixture;
  std::ofstream(fixture.date + "/calib_cam_to_cam.txt")
      << "R_rect_00: 1 0 0 0 1 0 0 0 1\nP_rect_02: 700 0 3.5 70 0 710 2.5 1.4 0 0 1 0.002\n";
  KittiOptions options;
  options.cameras = {2};
  const KittiRawReader reader(fixture.drive, options);
  EXPECT_EQ(reader.rig().cameras[0].intrinsics.width, 8);
  EXPECT_EQ(reader.rig().cameras[0].intrinsics.height, 6);
  EXPECT_EQ(reader.ReadFrame(0).images[0].cols, 8);
}

TEST(KittiRawReader, MissingFilesAreErrorsNamingThem) {
  FixtureDrive fixture;
  fs::remove(fixture.drive + "/image_02/data/0000000001.png");
  EXPECT_EQ(ErrorOf([&] { KittiRawReader reader(fixture.drive, {}); }),
            fixture.drive + "/image_02/data/0000000001.png: image file does not exist (the frame has a scan)");
  KittiOptions options;
  options.cameras = {0};
  const KittiRawReader reader(fixture.drive, options);
  std::ofstream(fixture.drive + "/velodyne_points/data/0000000001.bin") << "short";
  EXPECT_NE(ErrorOf([&] { reader.ReadFrame(1); }).find("velodyne_points/data/0000000001.bin: truncated KITTI scan"),
            std::string::npos);
  std::ofstream(fixture.drive + "/image_00/data/0000000002.png") << "not a png";
  EXPECT_EQ(ErrorOf([&] { reader.ReadFrame(2); }),
            fixture.drive + "/image_00/data/0000000002.png: cannot decode image (corrupt, truncated or not an image)");
  const Frame partial = reader.ReadFrameTolerant(2);  // the image is lost, the scan is read
  ASSERT_EQ(partial.faults.size(), 1u);
  EXPECT_TRUE(partial.images[0].empty());
  EXPECT_GT(partial.scan.size(), 0u);
  EXPECT_EQ(reader.ReadFrameTolerant(1).faults.size(), 1u);
  EXPECT_EQ(reader.ReadFrameTolerant(1).scan.size(), 0u);
  options.cameras = {1};
  EXPECT_EQ(ErrorOf([&] { KittiRawReader r(fixture.drive, options); }),
            fixture.drive + "/image_01/data: camera folder does not exist");
  options.cameras = {0};
  options.calib_dir = fixture.drive;
  EXPECT_EQ(ErrorOf([&] { KittiRawReader r(fixture.drive, options); }),
            fixture.drive + "/calib_cam_to_cam.txt: calibration file does not exist");
  fs::rename(fixture.date + "/calib_velo_to_cam.txt", fixture.date + "/moved.txt");
  options.calib_dir.clear();
  EXPECT_EQ(ErrorOf([&] { KittiRawReader r(fixture.drive, options); }),
            fixture.date + "/calib_velo_to_cam.txt: calibration file does not exist");
}

TEST(KittiRawReader, RealDriveProjectsAsTheDevkitFormula) {
  PDLVO_NEEDS_SHARED_DATA("kitti_2011_09_26_sfnd");
  const std::unique_ptr<Dataset> dataset = OpenDataset(kRealDrive, DatasetFormat::kAuto, {});
  ASSERT_EQ(dataset->num_frames(), 78);
  const Rig& rig = dataset->rig();
  ASSERT_EQ(rig.num_cameras(), 1);
  EXPECT_EQ(rig.cameras[0].name, "image_02");
  EXPECT_EQ(rig.cameras[0].intrinsics.width, 1242);
  EXPECT_EQ(rig.cameras[0].intrinsics.height, 375);
  EXPECT_FALSE(dataset->ground_truth());
  EXPECT_NEAR(dataset->stamps()[77].timestamp, 7.7, 1e-12);

  const Eigen::Matrix<double, 3, 4> P = DevkitProjection(kRealDrive, 2);
  const PinholeCamera& K = rig.cameras[0].intrinsics;
  const Eigen::Isometry3d& T_cam_body = rig.cameras[0].T_cam_body;
  // Kept as written: a rotation to the files' 7 digits.
  const Eigen::Matrix3d R = T_cam_body.linear();
  const double orthonormality = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  std::printf("max |R R^T - I| of T_cam_body: %.2g\n", orthonormality);
  EXPECT_LT(orthonormality, 1e-5);
  for (int i : {0, 77}) {
    const Frame frame = dataset->ReadFrame(i);
    ASSERT_EQ(frame.images.size(), 1u);
    // The colour PNG as OpenCV turns it gray.
    cv::Mat1b gray;
    cv::cvtColor(cv::imread(kRealDrive + "/image_02/data/" + (i == 0 ? "0000000000" : "0000000077") + ".png"), gray,
                 cv::COLOR_BGR2GRAY);
    cv::Mat1f expected;
    gray.convertTo(expected, CV_32F);
    EXPECT_EQ(cv::norm(frame.images[0], expected, cv::NORM_INF), 0.0);
    ASSERT_GT(frame.scan.size(), 60000u);
    ASSERT_LT(frame.scan.size(), 115000u);
    int inside_devkit = 0, inside_rig = 0, in_front = 0;
    double worst_px = 0.0;
    for (const pcl::PointXYZI& q : frame.scan.points) {
      const Eigen::Vector3d x(q.x, q.y, q.z);
      const Eigen::Vector3d h = P * x.homogeneous();
      const Eigen::Vector3d p_cam = T_cam_body * x;
      if (h.z() <= 0.1) continue;
      ASSERT_GT(p_cam.z(), 0.0);
      ++in_front;
      const Eigen::Vector2d devkit = h.head<2>() / h.z();
      const Eigen::Vector2d ours = K.Project(p_cam);
      worst_px = std::max(worst_px, (devkit - ours).norm());
      // The image covers [-0.5, W - 0.5] x [-0.5, H - 0.5] (pixel centres at integers).
      inside_devkit += devkit.x() >= -0.5 && devkit.x() < 1241.5 && devkit.y() >= -0.5 && devkit.y() < 374.5;
      inside_rig += K.IsInside(ours, -0.5);
    }
    std::printf("frame %d: %zu points, %d in front, %d in the image (%.1f%%; rig %d), worst difference %.2g px\n", i,
                frame.scan.size(), in_front, inside_devkit, 100.0 * inside_devkit / frame.scan.size(), inside_rig,
                worst_px);
    EXPECT_LT(worst_px, 1e-6);
    EXPECT_NEAR(inside_rig, inside_devkit, 2);
    // A forward camera with a 81-degree field of view sees a sixth to a fifth of a 360-degree sweep.
    EXPECT_GT(inside_devkit, 0.12 * frame.scan.size());
    EXPECT_LT(inside_devkit, 0.25 * frame.scan.size());
  }
}

}  // namespace
}  // namespace pdlvo
