// The Ford Campus reader: its text files, the recorded PPMs' half rows, a
// synthetic sequence with pcd/ scans and one with SCANS/*.mat read back (known
// extrinsics, intrinsics, times, pairing and poses), and the errors a user meets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>

#include "common/errors.h"
#include "io/ford_calibration.h"
#include "io/ford_reader.h"
#include "io/ford_scan_mat.h"
#include "io/open_dataset.h"
#include "lidar/lidar_scan_io.h"
#include "testing/input_error.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

using testing::ErrorOf;

// Ford's published x_lb3_c1 and x_lb3_c2 (../shared/data/calibration), as text and as numbers.
const char kMatrix1[] =
    "   -0.0010   -0.0038   -1.0000    0.4150\n   -1.0000   -0.0019    0.0010    0.0129\n"
    "   -0.0019    1.0000   -0.0038    0.2998\n";
const double kRt1[3][4] = {{-0.0010, -0.0038, -1.0000, 0.4150},
                           {-1.0000, -0.0019, 0.0010, 0.0129},
                           {-0.0019, 1.0000, -0.0038, 0.2998}};
const char kMatrix2[] =
    "    0.0026    0.0031   -1.0000    0.4173\n   -0.3100    0.9507    0.0022    0.3282\n"
    "    0.9507    0.3100    0.0034    0.0508\n";
const double kRt2[3][4] = {{0.0026, 0.0031, -1.0000, 0.4173},
                           {-0.3100, 0.9507, 0.0022, 0.3282},
                           {0.9507, 0.3100, 0.0034, 0.0508}};

// Full-size pinholes 40 x 16; the recorded PPMs are 40 x 8, as Ford's 1616 x 616.
constexpr int kWidth = 40, kFullHeight = 16, kRecordedHeight = 8;
const char kIntrinsics[] =
    "# k width height fx fy cx cy\n0 40 16 30 32 19.5 7.5\n1 40 16 31 33 20 8.25  # the second camera\n";

// A binary (P6) PPM whose pixel (v, u) has gray value value(v, u) in all three channels.
std::string Ppm(int width, int height, const std::function<int(int, int)>& value) {
  std::string bytes = "P6\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) bytes.append(3, static_cast<char>(value(v, u)));
  return bytes;
}

// An ASCII PCD with fields x y z only, as pcl::PointXYZ clouds are saved.
std::string XyzPcd(const std::vector<Eigen::Vector3d>& points) {
  std::ostringstream out;
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << points.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA ascii\n";
  for (const Eigen::Vector3d& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  return out.str();
}

// u, v of p_lidar in a camera given by its 3x4 numbers and pinhole, computed by hand.
Eigen::Vector2d ProjectByHand(const double rt[3][4], double fx, double fy, double cx, double cy,
                              const Eigen::Vector3d& p) {
  double c[3];
  for (int r = 0; r < 3; ++r) c[r] = rt[r][0] * p.x() + rt[r][1] * p.y() + rt[r][2] * p.z() + rt[r][3];
  return {fx * c[0] / c[2] + cx, fy * c[1] / c[2] + cy};
}

// A sequence with cameras 0 and 1 (x_lb3_c1, x_lb3_c2 in calib/), images
// 1..3 (camera 1 lacks image 2), pcd scans 1..3 and 5, Timestamp.log records
// 1..4 (none for scan 5). Image pixel (v, u) of camera k, image n: 10 v + k + n.
void WriteSequence(const TempDir& tmp) {
  tmp.Write("seq/Timestamp.log",
            "Frame Time1 Time2 Time3\n1 0 1257894000100000 7\n2 0 1257894000200000 7\n"
            "3 0 1257894000300000 7\n4 0 1257894000400000 7\n");
  for (int k : {0, 1})
    for (int n : {1, 2, 3}) {
      if (k == 1 && n == 2) continue;
      tmp.Write("seq/IMAGES/Cam" + std::to_string(k) + "/image" + FordNumber(n) + ".ppm",
                Ppm(kWidth, kRecordedHeight, [&](int v, int) { return 10 * v + k + n; }));
    }
  for (int n : {1, 2, 3, 5}) tmp.Write("seq/pcd/" + FordNumber(n) + ".pcd", XyzPcd({{0.2, 5.0, 0.5}, {double(n), 0.0, 0.0}}));
  tmp.Write("calib/x_lb3_c1.csv", kMatrix1);
  tmp.Write("calib/x_lb3_c2.csv", kMatrix2);
  tmp.Write("calib/ford_intrinsics.txt", kIntrinsics);
}

FordOptions TwoCameras(const TempDir& tmp) {
  FordOptions options;
  options.cameras = {0, 1};
  options.calib_dir = tmp.File("calib");
  options.scans = "pcd";
  return options;
}

TEST(FordPcd, XyzOnlyCloudsReadWithIntensityZeroWhenAllowed) {
  TempDir tmp;
  std::string binary =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  const float values[6] = {1.5f, -2.0f, 3.25f, 4.0f, 5.0f, 6.0f};
  binary.append(reinterpret_cast<const char*>(values), sizeof values);
  tmp.Write("xyz.pcd", binary);
  const LidarScan scan = ReadPcdScan(tmp.File("xyz.pcd"), PcdIntensity::kOptional);
  ASSERT_EQ(scan.size(), 2u);
  EXPECT_EQ(scan.points[0].z, 3.25f);
  EXPECT_EQ(scan.points[1].x, 4.0f);
  EXPECT_EQ(scan.points[1].intensity, 0.0f);
  EXPECT_EQ(ErrorOf([&] { ReadPcdScan(tmp.File("xyz.pcd")); }), tmp.File("xyz.pcd") + ": PCD needs fields x y z intensity");
  tmp.Write("short.pcd", binary.substr(0, binary.size() - 4));
  EXPECT_EQ(ErrorOf([&] { ReadPcdScan(tmp.File("short.pcd"), PcdIntensity::kOptional); }).find(tmp.File("short.pcd") +
                                                                                             ": truncated PCD"),
            0u);
}

TEST(FordCalibration, CameraMatrixIsTheLidarToCameraTransform) {
  TempDir tmp;
  tmp.Write("c1.csv", kMatrix1);
  const Eigen::Isometry3d T = ReadFordCameraMatrix(tmp.File("c1.csv"));
  const Eigen::Vector3d p(0.3, -2.0, 4.0);
  Eigen::Vector3d by_hand;
  for (int r = 0; r < 3; ++r) by_hand[r] = kRt1[r][0] * p.x() + kRt1[r][1] * p.y() + kRt1[r][2] * p.z() + kRt1[r][3];
  EXPECT_LT((T * p - by_hand).norm(), 1e-3);  // the 4-decimal rotation is re-orthonormalised
  EXPECT_LT((T.linear() * T.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  tmp.Write("commas.csv", "1,0,0,1\n0,1,0,2\n0,0,1,3\n");
  EXPECT_EQ(ReadFordCameraMatrix(tmp.File("commas.csv")).translation(), Eigen::Vector3d(1, 2, 3));

  const std::pair<std::string, std::string> faults[] = {
      {"1 0 0 1\n0 1 0 2\n0 0 nan 3\n", "line 3: 'nan' is not a finite number"},
      {"1 0 0\n0 1 0\n0 0 1\n", "expected 3 rows of 4 numbers [R | t] (line 1)"},
      {"1 0 0 1\n0 1 0 2\n", "expected 3 rows of 4 numbers [R | t], got 2 row(s)"},
      {"1 0 0 1\n0 1 0 2\n0 0 1 3\n0 0 0 1\n", "expected 3 rows of 4 numbers [R | t] (line 4)"},
      {"1 0 0 1\n0 1 0 2\n0 0 -1 3\n", "the left 3x3 is not a rotation"},
      {"2 0 0 1\n0 1 0 2\n0 0 1 3\n", "the left 3x3 is not a rotation"},
  };
  for (const auto& [text, message] : faults) {
    tmp.Write("bad.csv", text);
    const std::string error = ErrorOf([&] { ReadFordCameraMatrix(tmp.File("bad.csv")); });
    EXPECT_EQ(error.find(tmp.File("bad.csv") + ": " + message), 0u) << error;
  }
  EXPECT_EQ(ErrorOf([&] { ReadFordCameraMatrix(tmp.File("none.csv")); }),
            tmp.File("none.csv") + ": camera matrix file does not exist");
}

TEST(FordCalibration, PublishedMatricesFormARing) {
  PDLVO_NEEDS_SHARED_DATA("calibration/ford_x_lb3_c1.csv");
  for (int n = 1; n <= 5; ++n) {
    const Eigen::Isometry3d ours =
        ReadFordCameraMatrix(PDLVO_SHARED_DIR "/data/calibration/ford_x_lb3_c" + std::to_string(n) + ".csv");
    // The Ladybug3 ring: centres 0.42 m above the scan origin, horizontal optical
    // axes 72 degrees apart (c1 along +y).
    const Eigen::Vector3d centre = ours.inverse().translation();
    const Eigen::Vector3d axis = ours.linear().row(2).transpose();
    EXPECT_NEAR(centre.z(), 0.416, 0.002) << n;
    EXPECT_LT(std::abs(axis.z()), 0.01) << n;
    const double azimuth = std::atan2(axis.y(), axis.x()) * 180.0 / M_PI;
    EXPECT_NEAR(std::remainder(azimuth - (90.0 - 72.0 * (n - 1)), 360.0), 0.0, 2.0) << n;
  }
}

TEST(FordCalibration, IntrinsicsFile) {
  TempDir tmp;
  tmp.Write("k.txt", kIntrinsics);
  const std::map<int, PinholeCamera> K = ReadFordIntrinsics(tmp.File("k.txt"));
  ASSERT_EQ(K.size(), 2u);
  EXPECT_EQ(K.at(1).width, 40);
  EXPECT_EQ(K.at(1).height, 16);
  EXPECT_EQ(K.at(1).fx, 31.0);
  EXPECT_EQ(K.at(1).fy, 33.0);
  EXPECT_EQ(K.at(1).cx, 20.0);
  EXPECT_EQ(K.at(1).cy, 8.25);
  const std::pair<std::string, std::string> faults[] = {
      {"0 40 16 30 32 19.5\n", "line 1: expected 'k width height fx fy cx cy' (7 numbers)"},
      {"0 40 16 30 32 19.5 7.5\n0 40 16 30 32 19.5 7.5\n", "line 2: camera 0 is given twice"},
      {"0 40.5 16 30 32 19.5 7.5\n", "line 1: camera number, width and height must be integers"},
      {"0 40 16 -30 32 19.5 7.5\n", "line 1: width, height, fx and fy must be positive"},
      {"0 40 16 30 32 inf 7.5\n", "line 1: 'inf' is not a finite number"},
      {"# nothing\n", "no camera"},
  };
  for (const auto& [text, message] : faults) {
    tmp.Write("bad.txt", text);
    const std::string error = ErrorOf([&] { ReadFordIntrinsics(tmp.File("bad.txt")); });
    EXPECT_EQ(error.find(tmp.File("bad.txt") + ": " + message), 0u) << error;
  }
}

TEST(FordCalibration, TimestampLogSkipsItsHeaderAndReadsTheChosenColumn) {
  TempDir tmp;
  tmp.Write("Timestamp.log", "Frame Time\n4 10.5 1257894000100000 3\n\n5 11.5 1257894000200000 3\n");
  const std::map<int, double> column3 = ReadFordTimestampLog(tmp.File("Timestamp.log"), 3);
  ASSERT_EQ(column3.size(), 2u);
  EXPECT_EQ(column3.at(4), 1257894000100000.0);
  EXPECT_EQ(column3.at(5), 1257894000200000.0);
  EXPECT_EQ(ReadFordTimestampLog(tmp.File("Timestamp.log"), 2).at(5), 11.5);
  tmp.Write("bare.log", "4 10.5 20.5 3\n");  // no header: the first line is a record
  EXPECT_EQ(ReadFordTimestampLog(tmp.File("bare.log"), 3).at(4), 20.5);

  const std::pair<std::string, std::string> faults[] = {
      {"Frame Time\n1 2 3 4\ngarbage here\n", "line 3: 'garbage' is not a finite number"},
      {"Frame Time\n1 2 3 4\n2 3 4\n", "line 3: expected '<frame number> <number> <number> <number>'"},
      {"Frame Time\n1.5 2 3 4\n", "line 2: expected '<frame number> <number> <number> <number>'"},
      {"Frame Time\n1 2 3 4\n1 2 5 4\n", "line 3: frame 1 is given twice"},
      {"Frame Time\n", "no records"},
      {"\x01\x02\xff\xfe binary\n\x7f", "line 2: '\x7f' is not a finite number"},
  };
  for (const auto& [text, message] : faults) {
    tmp.Write("bad.log", text);
    const std::string error = ErrorOf([&] { ReadFordTimestampLog(tmp.File("bad.log"), 3); });
    EXPECT_EQ(error.find(tmp.File("bad.log") + ": " + message), 0u) << error;
  }
  EXPECT_NE(ErrorOf([&] { ReadFordTimestampLog(tmp.File("Timestamp.log"), 1); }).find("must be 2, 3 or 4"),
            std::string::npos);
}

TEST(FordCalibration, HalfRowImagesKeepOrHalveThePinhole) {
  const PinholeCamera full{1616, 1232, 400.0, 402.0, 800.25, 610.75};
  const PinholeCamera doubled = FordImageCamera(full, 1616, 616, true, "img.ppm");
  EXPECT_EQ(doubled.height, 1232);
  EXPECT_EQ(doubled.fy, 402.0);
  const PinholeCamera half = FordImageCamera(full, 1616, 616, false, "img.ppm");
  EXPECT_EQ(half.width, 1616);
  EXPECT_EQ(half.height, 616);
  EXPECT_EQ(half.fx, 400.0);
  EXPECT_EQ(half.cx, 800.25);
  EXPECT_DOUBLE_EQ(half.fy, 201.0);
  EXPECT_DOUBLE_EQ(half.cy, (610.75 + 0.5) / 2 - 0.5);
  EXPECT_EQ(FordImageCamera(full, 1616, 1232, false, "img.ppm").height, 1232);
  EXPECT_EQ(ErrorOf([&] { FordImageCamera(full, 1232, 1616, true, "img.ppm"); }),
            "img.ppm: image is 1232x1616 but the intrinsics are for 1616x1232 (or images of half its rows)");
}

TEST(FordReader, PcdSequenceReadsBackItsGeometryTimesAndPairing) {
  TempDir tmp;
  WriteSequence(tmp);
  const FordReader reader(tmp.File("seq"), TwoCameras(tmp));
  EXPECT_FALSE(reader.reads_mat());
  EXPECT_FALSE(reader.ground_truth());
  // Scan 2 lacks Cam1's image, scan 5 a Timestamp.log record.
  ASSERT_EQ(reader.num_frames(), 2);
  EXPECT_EQ(reader.stamps()[0].index, 1);
  EXPECT_EQ(reader.stamps()[1].index, 3);
  EXPECT_EQ(reader.image_number(1), 3);
  EXPECT_DOUBLE_EQ(reader.stamps()[0].timestamp, 1257894000.1 - 0.085);
  EXPECT_DOUBLE_EQ(reader.stamps()[1].timestamp, 1257894000.3 - 0.085);
  const std::vector<std::string> warnings = reader.Warnings();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("skipped 1 scan(s) whose number has no record in " + tmp.File("seq/Timestamp.log")),
            std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[1].find("skipped 1 scan(s) without an image of every camera (first: no " +
                             tmp.File("seq/IMAGES/Cam1/image0002.ppm") + ")"),
            std::string::npos)
      << warnings[1];

  // Rig: body = LiDAR frame, camera c has x_lb3_c<c+1> and the full-size pinhole.
  const Rig& rig = reader.rig();
  ASSERT_EQ(rig.num_cameras(), 2);
  EXPECT_EQ(rig.cameras[0].name, "lb3_cam0");
  EXPECT_TRUE(rig.T_body_lidar.isApprox(Eigen::Isometry3d::Identity()));
  const Eigen::Vector3d p(0.2, 5.0, 0.5);  // in front of camera 0 (c1 looks along +y)
  const Eigen::Vector2d expected0 = ProjectByHand(kRt1, 30, 32, 19.5, 7.5, p);
  const Eigen::Vector3d p_cam0 = rig.cameras[0].T_cam_body * rig.T_body_lidar * p;
  ASSERT_GT(p_cam0.z(), 0.0);
  EXPECT_LT((rig.cameras[0].intrinsics.Project(p_cam0) - expected0).norm(), 0.01);
  EXPECT_TRUE(rig.cameras[0].intrinsics.IsInside(expected0));
  const Eigen::Vector3d q(4.0, 1.5, 0.3);  // in front of camera 1 (c2 looks 18 degrees left of +x)
  const Eigen::Vector2d expected1 = ProjectByHand(kRt2, 31, 33, 20, 8.25, q);
  EXPECT_LT((rig.cameras[1].intrinsics.Project(rig.cameras[1].T_cam_body * q) - expected1).norm(), 0.01);
  EXPECT_EQ(rig.cameras[1].intrinsics.width, kWidth);
  EXPECT_EQ(rig.cameras[1].intrinsics.height, kFullHeight);

  // Frame 1 = scan 3 with images 3: rows doubled (pixel centres: recorded row
  // (v + 0.5) / 2 - 0.5), the xyz-only scan with intensity 0.
  const Frame frame = reader.ReadFrame(1);
  EXPECT_EQ(frame.index, 3);
  ASSERT_EQ(frame.images.size(), 2u);
  ASSERT_EQ(frame.images[1].rows, kFullHeight);
  ASSERT_EQ(frame.images[1].cols, kWidth);
  EXPECT_FLOAT_EQ(frame.images[1](0, 5), 0 + 1 + 3);                // clamped at the top
  EXPECT_FLOAT_EQ(frame.images[1](2, 5), 10 * 0.75f + 1 + 3);        // recorded row 0.75
  EXPECT_FLOAT_EQ(frame.images[1](15, 7), 10 * 7 + 1 + 3);           // clamped at the bottom
  EXPECT_FLOAT_EQ(frame.images[0](9, 0), 10 * 4.25f + 0 + 3);        // recorded row 4.25
  ASSERT_EQ(frame.scan.size(), 2u);
  EXPECT_FLOAT_EQ(frame.scan.points[1].x, 3.0f);
  EXPECT_FLOAT_EQ(frame.scan.points[0].y, 5.0f);
  EXPECT_EQ(frame.scan.points[0].intensity, 0.0f);
  EXPECT_NE(reader.Description().find("Ford Campus " + tmp.File("seq") + ": 2 frames (scans 0001..0003, pcd/*.pcd), "
                                      "cameras Cam0,Cam1 at 40x16 (rows doubled from 40x8)"),
            std::string::npos)
      << reader.Description();
}

TEST(FordReader, OptionsKeepTheHalfRowsPickTheTimeColumnAndTheScanWindow) {
  TempDir tmp;
  WriteSequence(tmp);
  FordOptions options = TwoCameras(tmp);
  options.double_rows = false;
  options.timestamp_column = 4;  // 7 us everywhere: only the first frame keeps an increasing time
  options.camera_time_offset = 0.0;
  const FordReader reader(tmp.File("seq"), options);
  ASSERT_EQ(reader.num_frames(), 1);
  EXPECT_EQ(reader.stamps()[0].timestamp, 7e-6);
  EXPECT_NE(reader.Warnings().back().find("whose image time is not after the previous frame's"), std::string::npos);
  const PinholeCamera& K = reader.rig().cameras[0].intrinsics;
  EXPECT_EQ(K.height, kRecordedHeight);
  EXPECT_DOUBLE_EQ(K.fy, 16.0);
  EXPECT_DOUBLE_EQ(K.cy, (7.5 + 0.5) / 2 - 0.5);
  // The point lands where the full-size pinhole puts it, in half-row pixels.
  const Eigen::Vector3d p(0.2, 5.0, 0.5);
  const Eigen::Vector2d full = ProjectByHand(kRt1, 30, 32, 19.5, 7.5, p);
  const Eigen::Vector2d half = K.Project(Eigen::Vector3d(reader.rig().cameras[0].T_cam_body * p));
  EXPECT_NEAR(half.x(), full.x(), 0.01);
  EXPECT_NEAR(half.y(), (full.y() + 0.5) / 2 - 0.5, 0.01);
  const Frame frame = reader.ReadFrame(0);
  EXPECT_EQ(frame.images[0].rows, kRecordedHeight);
  EXPECT_EQ(frame.images[0](3, 2), 10 * 3 + 0 + 1);

  // The paper's pairing, Cam<n> with x_lb3_c<n>, and a scan window.
  options = TwoCameras(tmp);
  options.cameras = {1};
  options.calibration = {2};
  options.first_scan = 3;
  options.last_scan = 3;
  const FordReader one(tmp.File("seq"), options);
  ASSERT_EQ(one.num_frames(), 1);
  EXPECT_EQ(one.stamps()[0].index, 3);
  EXPECT_TRUE(one.Warnings().empty());
  EXPECT_TRUE(one.rig().cameras[0].T_cam_body.isApprox(ReadFordCameraMatrix(tmp.File("calib/x_lb3_c2.csv"))));
}

TEST(FordReader, CalibrationIsFoundBesideTheSequenceOrInTheDefaultFolder) {
  TempDir tmp;
  WriteSequence(tmp);
  FordOptions options = TwoCameras(tmp);
  options.calib_dir.clear();
  const std::string error = ErrorOf([&] { FordReader(tmp.File("seq"), options); });
  EXPECT_EQ(error.find(tmp.File("seq") + ": no x_lb3_c1.csv (or ford_x_lb3_c<n>.csv) in this folder, its parent"),
            0u)
      << error;
  options.default_calib_dir = tmp.File("calib");
  EXPECT_EQ(FordReader(tmp.File("seq"), options).calib_dir(), tmp.File("calib"));
  // The shared folder's names (ford_x_lb3_c<n>.csv) in the sequence's parent win over the default.
  tmp.Write("ford_x_lb3_c1.csv", kMatrix1);
  tmp.Write("ford_x_lb3_c2.csv", kMatrix2);
  tmp.Write("ford_intrinsics.txt", kIntrinsics);
  EXPECT_EQ(FordReader(tmp.File("seq"), options).calib_dir(), fs::path(tmp.path()).lexically_normal().string());
}

TEST(FordReader, BadInputIsAnErrorNamingTheFile) {
  TempDir tmp;
  WriteSequence(tmp);
  const FordOptions options = TwoCameras(tmp);
  const auto open_error = [&] { return ErrorOf([&] { FordReader(tmp.File("seq"), options); }); };

  // A truncated PPM: at opening when it is the first frame's, else when its frame is read.
  const std::string first = tmp.File("seq/IMAGES/Cam0/image0001.ppm");
  const std::string good = Ppm(kWidth, kRecordedHeight, [](int, int) { return 9; });
  tmp.Write("seq/IMAGES/Cam0/image0001.ppm", good.substr(0, good.size() / 2));
  EXPECT_EQ(open_error(), first + ": cannot decode image (corrupt, truncated or not an image)");
  tmp.Write("seq/IMAGES/Cam0/image0001.ppm", good);
  tmp.Write("seq/IMAGES/Cam1/image0003.ppm", good.substr(0, good.size() - 5));
  const FordReader reader(tmp.File("seq"), options);
  EXPECT_EQ(ErrorOf([&] { reader.ReadFrame(1); }),
            tmp.File("seq/IMAGES/Cam1/image0003.ppm") + ": cannot decode image (corrupt, truncated or not an image)");
  tmp.Write("seq/IMAGES/Cam1/image0003.ppm", Ppm(kWidth, 4, [](int, int) { return 9; }));
  EXPECT_EQ(ErrorOf([&] { reader.ReadFrame(1); }),
            tmp.File("seq/IMAGES/Cam1/image0003.ppm") + ": image is 40x4 but the first frame's of this camera is 40x8");
  tmp.Write("seq/IMAGES/Cam1/image0003.ppm", good);
  tmp.Write("seq/pcd/0003.pcd", "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 0\nPOINTS 0\nDATA ascii\n");
  EXPECT_EQ(ErrorOf([&] { reader.ReadFrame(1); }), tmp.File("seq/pcd/0003.pcd") + ": PCD needs fields x y z");
  {  // Read tolerantly, the frame keeps its images and lists the scan.
    const Frame partial = reader.ReadFrameTolerant(1);
    ASSERT_EQ(partial.faults.size(), 1u);
    EXPECT_EQ(partial.faults[0], tmp.File("seq/pcd/0003.pcd") + ": PCD needs fields x y z");
    EXPECT_FALSE(partial.images[1].empty());
    EXPECT_EQ(partial.scan.size(), 0u);
  }
  EXPECT_EQ(ErrorOf([&] { reader.ReadFrame(2); }), tmp.File("seq") + ": frame 2 out of range (2 frames)");

  // A first image of another size than the intrinsics say.
  tmp.Write("seq/IMAGES/Cam0/image0001.ppm", Ppm(kWidth, 5, [](int, int) { return 9; }));
  EXPECT_EQ(open_error(), first + ": image is 40x5 but the intrinsics are for 40x16 (or images of half its rows)");
  tmp.Write("seq/IMAGES/Cam0/image0001.ppm", good);

  tmp.Write("seq/Timestamp.log", "Frame Time\n1 0 1257894000100000 7\n2 0 garbage 7\n");
  EXPECT_EQ(open_error(), tmp.File("seq/Timestamp.log") + ": line 3: 'garbage' is not a finite number");
  fs::remove(tmp.File("seq/Timestamp.log"));
  EXPECT_EQ(open_error(),
            tmp.File("seq/Timestamp.log") + ": timestamp log does not exist (the times of the pcd/ scans)");
  tmp.Write("seq/Timestamp.log", "Frame Time\n9 0 1 7\n");
  EXPECT_EQ(open_error(), tmp.File("seq") + ": no frame left to read (see the warnings above)");
  tmp.Write("seq/Timestamp.log", "Frame Time\n1 0 1257894000100000 7\n3 0 1257894000300000 7\n");

  tmp.Write("calib/x_lb3_c2.csv", "1 0 0 0.4\n0 1 0 nan\n0 0 1 0\n");
  EXPECT_EQ(open_error(), tmp.File("calib/x_lb3_c2.csv") + ": line 2: 'nan' is not a finite number");
  fs::remove(tmp.File("calib/x_lb3_c2.csv"));
  EXPECT_EQ(open_error(), tmp.File("calib/x_lb3_c2.csv") + ": camera matrix file does not exist");
  tmp.Write("calib/x_lb3_c2.csv", kMatrix2);
  tmp.Write("calib/ford_intrinsics.txt", "0 40 16 30 32 19.5 7.5\n");
  EXPECT_EQ(open_error(), tmp.File("calib/ford_intrinsics.txt") + ": no line for camera 1");
  fs::remove(tmp.File("calib/ford_intrinsics.txt"));
  EXPECT_EQ(open_error().find(tmp.File("calib/ford_intrinsics.txt") + ": intrinsics file does not exist"), 0u);
  tmp.Write("calib/ford_intrinsics.txt", kIntrinsics);
  EXPECT_EQ(FordReader(tmp.File("seq"), options).num_frames(), 2);

  FordOptions bad = options;
  bad.cameras = {0, 6};
  EXPECT_EQ(ErrorOf([&] { FordReader(tmp.File("seq"), bad); }),
            tmp.File("seq") + ": Ladybug3 camera 6 does not exist (cameras are 0..5)");
  bad.cameras = {0, 2};
  EXPECT_EQ(ErrorOf([&] { FordReader(tmp.File("seq"), bad); }),
            tmp.File("seq/IMAGES/Cam2") + ": camera folder does not exist");
  bad = options;
  bad.calibration = {1};
  EXPECT_EQ(ErrorOf([&] { FordReader(tmp.File("seq"), bad); }), "Ford: 1 calibration numbers for 2 cameras");
  bad = options;
  bad.scans = "mat";
  EXPECT_EQ(ErrorOf([&] { FordReader(tmp.File("seq"), bad); }),
            tmp.File("seq/SCANS") + ": scan folder does not exist");
  bad.scans = "bin";
  EXPECT_EQ(ErrorOf([&] { FordReader(tmp.File("seq"), bad); }), "Ford scans must be auto, pcd or mat, not 'bin'");
}

TEST(FordReader, UndistortionMapsRemapTheRowDoubledImages) {
  TempDir tmp;
  WriteSequence(tmp);
  // Every undistorted pixel samples the row-doubled image one column to the right.
  for (int k : {0, 1}) {
    std::ostringstream map;
    map << "width/cols = " << kWidth << " , height/rows = " << kFullHeight << "\n";
    for (int v = 0; v < kFullHeight; ++v)
      for (int u = 0; u < kWidth; ++u) map << v << " " << u << " " << v << " " << u + 1 << "\n";
    tmp.Write("u2d/U2D_Cam" + std::to_string(k) + "_40X16.txt", map.str());
  }
  FordOptions options = TwoCameras(tmp);
  options.undistortion_dir = tmp.File("u2d");
  const FordReader reader(tmp.File("seq"), options);
  const Frame frame = reader.ReadFrame(1);
  EXPECT_FLOAT_EQ(frame.images[0](2, 5), 10 * 0.75f + 0 + 3);
  const cv::Mat& mask = reader.rig().cameras[0].mask;
  ASSERT_FALSE(mask.empty());
  EXPECT_NE(mask.at<uint8_t>(3, kWidth - 2), 0);
  EXPECT_EQ(mask.at<uint8_t>(3, kWidth - 1), 0);  // samples column 40, outside
  EXPECT_NE(reader.Description().find("(rows doubled from 40x8, undistorted)"), std::string::npos);
  options.double_rows = false;
  const std::string error = ErrorOf([&] { FordReader(tmp.File("seq"), options); });
  EXPECT_NE(error.find("undistortion maps are for full-size images"), std::string::npos) << error;
}

TEST(FordReader, OpenDatasetRecognisesTheLayout) {
  TempDir tmp;
  WriteSequence(tmp);
  EXPECT_EQ(ParseDatasetFormat("ford"), DatasetFormat::kFord);
  EXPECT_EQ(DetectDatasetFormat(tmp.File("seq")), DatasetFormat::kFord);
  DatasetOptions options;
  options.ford = TwoCameras(tmp);
  options.ford.scans = "auto";  // pcd/ is the only scan folder
  const std::unique_ptr<Dataset> dataset = OpenDataset(tmp.File("seq"), DatasetFormat::kAuto, options);
  EXPECT_EQ(dataset->num_frames(), 2);
  EXPECT_NE(dataset->Description().find("Ford Campus"), std::string::npos);
}

// SCANS/ with scans 5..8 paired with images 1, 1, 2, 3 (as Ford's script pairs
// the scans before the first image with image 1), poses X_wv.
Vector6d Pose(int i) { return (Vector6d() << 10.0 + i, -3.0 + 0.5 * i, 0.1 * i, 0.01 * i, -0.02 * i, 0.3 * i).finished(); }

void WriteMatSequence(const TempDir& tmp) {
  WriteSequence(tmp);
  fs::create_directories(tmp.File("seq/SCANS"));
  const int images[] = {1, 1, 2, 3};
  for (int i = 0; i < 4; ++i) {
    FordMatScan scan;
    scan.timestamp_laser_us = 1257894000000000.0 + 100000.0 * i;
    scan.timestamp_camera_us = 1257894000015000.0 + 100000.0 * images[i];
    scan.image_index = images[i];
    scan.x_wv = Pose(i);
    pcl::PointXYZI p;
    p.x = 1.0f + i;
    p.y = 2.0f;
    p.z = -0.5f;
    p.intensity = 0.2f;
    scan.scan.points.push_back(p);
    p.x = std::nanf("");
    scan.scan.points.push_back(p);
    WriteFordMatScan(scan, tmp.File("seq/SCANS/Scan" + FordNumber(5 + i) + ".mat"));
  }
  fs::create_directories(tmp.File("seq/IMAGES/Cam1"));
  tmp.Write("seq/IMAGES/Cam1/image0002.ppm", Ppm(kWidth, kRecordedHeight, [](int, int) { return 3; }));
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

Eigen::Isometry3d SscByHand(const Vector6d& x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(x[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(x[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(x[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = x.head<3>();
  return T;
}

TEST(FordReaderMat, ScanFilesGiveThePairingTimesAndGroundTruth) {
  if (!FordMatSupported()) GTEST_SKIP() << "built without libmatio";
  TempDir tmp;
  WriteMatSequence(tmp);
  FordOptions options = TwoCameras(tmp);
  options.scans = "auto";  // SCANS/ wins over pcd/ in a build with matio
  const FordReader reader(tmp.File("seq"), options);
  EXPECT_TRUE(reader.reads_mat());
  // Scan 6 reuses image 1: skipped.
  ASSERT_EQ(reader.num_frames(), 3);
  EXPECT_EQ(reader.stamps()[1].index, 7);
  EXPECT_EQ(reader.image_number(1), 2);
  EXPECT_DOUBLE_EQ(reader.stamps()[2].timestamp, 1257894000.315);
  ASSERT_EQ(reader.Warnings().size(), 1u);
  EXPECT_NE(reader.Warnings()[0].find("skipped 1 scan(s) whose image time is not after"), std::string::npos);

  ASSERT_TRUE(reader.ground_truth());
  const Trajectory& gt = *reader.ground_truth();
  ASSERT_EQ(gt.size(), 3u);
  const Eigen::Isometry3d T_vl = SscByHand(options.x_vehicle_lidar);
  const int pose_of_frame[] = {0, 2, 3};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Isometry3d expected =
        (SscByHand(Pose(0)) * T_vl).inverse() * SscByHand(Pose(pose_of_frame[i])) * T_vl;
    EXPECT_EQ(gt[i].t, reader.stamps()[i].timestamp);
    EXPECT_TRUE(gt[i].T_w_b.isApprox(expected, 1e-12)) << i;
  }
  // The LiDAR sits 2.4 m ahead of the vehicle origin: the vehicle's yaw makes it swing.
  EXPECT_GT((gt[2].T_w_b.translation() - (SscByHand(Pose(0)).inverse() * SscByHand(Pose(3))).translation()).norm(),
            0.1);

  const Frame frame = reader.ReadFrame(2);
  EXPECT_EQ(frame.index, 8);
  ASSERT_EQ(frame.scan.size(), 1u);  // the NaN point is dropped
  EXPECT_FLOAT_EQ(frame.scan.points[0].x, 4.0f);
  EXPECT_FLOAT_EQ(frame.scan.points[0].intensity, 0.2f);
  EXPECT_FLOAT_EQ(frame.images[0](0, 0), 0 + 0 + 3);
  EXPECT_NE(reader.Description().find("3 frames (scans 0005..0008, SCANS/*.mat)"), std::string::npos);
  EXPECT_NE(reader.Description().find("ground truth SCAN.X_wv"), std::string::npos);

  options.scans = "pcd";
  EXPECT_FALSE(FordReader(tmp.File("seq"), options).reads_mat());
}

TEST(FordReaderMat, BrokenScanFilesAreErrorsNamingThem) {
  if (!FordMatSupported()) GTEST_SKIP() << "built without libmatio";
  TempDir tmp;
  WriteMatSequence(tmp);
  const std::string path = tmp.File("seq/SCANS/Scan0007.mat");
  const FordMatScan read = ReadFordMatScan(path, true);
  EXPECT_EQ(read.image_index, 2);
  EXPECT_EQ(read.timestamp_laser_us, 1257894000200000.0);
  // Cut anywhere, plain or compressed (MATLAB's default), the file is an error naming it, never a crash.
  for (bool compressed : {false, true}) {
    WriteFordMatScan(read, path, compressed);
    const std::string whole = ReadBytes(path);
    EXPECT_EQ(ReadFordMatScan(path, true).scan.size(), 1u);
    for (std::size_t length = 0; length < whole.size(); length += (length < 200 ? 1 : 13)) {
      tmp.Write("seq/SCANS/Scan0007.mat", whole.substr(0, length));
      const std::string error = ErrorOf([&] { ReadFordMatScan(path, true); });
      EXPECT_EQ(error.find(path + ": "), 0u) << length << " of " << whole.size() << ": " << error;
    }
  }
  FordOptions options = TwoCameras(tmp);
  options.scans = "mat";
  const std::string listing = ErrorOf([&] { FordReader(tmp.File("seq"), options); });
  EXPECT_EQ(listing.find(path + ": truncated .mat file"), 0u) << listing;
  tmp.Write("seq/SCANS/Scan0007.mat", "MATLAB 5.0 MAT-file, but nothing after it");
  EXPECT_EQ(ErrorOf([&] { ReadFordMatScan(path, true); }).find(path + ": "), 0u);
  EXPECT_EQ(ErrorOf([&] { ReadFordMatScan(tmp.File("seq/SCANS/Scan0099.mat"), true); }),
            tmp.File("seq/SCANS/Scan0099.mat") + ": scan file does not exist");

  // A scan without X_wv: no ground truth, with a warning; a non-finite time: an error.
  FordMatScan scan = read;
  scan.x_wv.reset();
  WriteFordMatScan(scan, path);
  const FordReader reader(tmp.File("seq"), options);
  EXPECT_FALSE(reader.ground_truth());
  EXPECT_NE(reader.Warnings().back().find("no ground truth: 1 scan(s) have no SCAN.X_wv"), std::string::npos);
  scan.timestamp_camera_us = std::nan("");
  WriteFordMatScan(scan, path);
  EXPECT_EQ(ErrorOf([&] { ReadFordMatScan(path, false); }),
            path + ": SCAN.timestamp_camera must be one finite number");
}

TEST(FordReaderMat, WithoutMatioAScansOnlyFolderSaysHowToConvert) {
  if (FordMatSupported()) GTEST_SKIP() << "built with libmatio";
  TempDir tmp;
  WriteSequence(tmp);
  fs::remove_all(tmp.File("seq/pcd"));
  tmp.Write("seq/SCANS/Scan0001.mat", "MATLAB 5.0 MAT-file");
  FordOptions options = TwoCameras(tmp);
  options.scans = "auto";
  const std::string error = ErrorOf([&] { FordReader(tmp.File("seq"), options); });
  EXPECT_EQ(error.find(tmp.File("seq/SCANS") + ": this pdlvo was built without libmatio"), 0u) << error;
  EXPECT_NE(error.find("convert the scans to pcd/%04d.pcd"), std::string::npos) << error;
  EXPECT_EQ(ErrorOf([&] { ReadFordMatScan(tmp.File("seq/SCANS/Scan0001.mat"), true); })
                .find(tmp.File("seq/SCANS/Scan0001.mat") + ": this pdlvo was built without libmatio"),
            0u);
}

}  // namespace
}  // namespace pdlvo
