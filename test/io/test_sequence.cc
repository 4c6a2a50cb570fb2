#include "io/sequence.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "common/errors.h"
#include "lidar/lidar_scan_io.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

namespace fs = std::filesystem;

Rig TwoCameraRig() {
  Rig rig;
  for (int c = 0; c < 2; ++c) {
    RigCamera cam;
    cam.name = "cam" + std::to_string(c);
    cam.intrinsics = PinholeCamera{32, 24, 30.0, 30.0, 15.5, 11.5};
    cam.T_cam_body = MakeIsometry(SO3Exp(Eigen::Vector3d(0, c * 1.2, 0)), Eigen::Vector3d(0.1 * c, 0, 0));
    rig.cameras.push_back(cam);
  }
  rig.T_body_lidar.translation() << 0, 0, 0.5;
  return rig;
}

LidarScan RandomScan(std::mt19937& rng, int n, bool with_time) {
  std::uniform_real_distribution<float> d(-20, 20);
  LidarScan scan;
  for (int i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = d(rng);
    p.y = d(rng);
    p.z = d(rng);
    p.intensity = std::abs(d(rng));
    scan.points.push_back(p);
    if (with_time) scan.time.push_back(0.1f * i / n);
  }
  return scan;
}

Frame MakeFrame(std::mt19937& rng, const Rig& rig, int index, double t) {
  Frame frame;
  frame.index = index;
  frame.timestamp = t;
  std::uniform_int_distribution<int> value(0, 255);
  for (const RigCamera& cam : rig.cameras) {
    ImageF img(cam.intrinsics.height, cam.intrinsics.width);
    for (auto& px : img) px = static_cast<float>(value(rng));
    frame.images.push_back(img);
  }
  frame.scan = RandomScan(rng, 100 + index, index % 2 == 0);
  return frame;
}

// Writes a 3-frame sequence and returns its folder.
std::string WriteSequence(const testing::TempDir& dir, std::mt19937& rng) {
  const std::string seq = dir.File("seq");
  SequenceWriter writer(seq, TwoCameraRig());
  for (int i = 0; i < 3; ++i) writer.WriteFrame(MakeFrame(rng, TwoCameraRig(), i, 100.0 + 0.2 * i));
  return seq;
}

using testing::ErrorOf;

TEST(Sequence, WriteReadRoundTrip) {
  testing::TempDir dir;
  std::mt19937 rng(1), rng_copy(1);
  const std::string seq = WriteSequence(dir, rng);
  const SequenceReader reader(seq);
  ASSERT_EQ(reader.num_frames(), 3);
  EXPECT_EQ(reader.rig().num_cameras(), 2);
  EXPECT_FALSE(reader.ground_truth().has_value());
  for (int i = 0; i < 3; ++i) {
    const Frame expected = MakeFrame(rng_copy, TwoCameraRig(), i, 100.0 + 0.2 * i);
    const Frame frame = reader.ReadFrame(i);
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.timestamp, 100.0 + 0.2 * i, 1e-9);
    ASSERT_EQ(frame.images.size(), 2u);
    for (int c = 0; c < 2; ++c) EXPECT_EQ(cv::norm(frame.images[c], expected.images[c], cv::NORM_INF), 0.0);
    ASSERT_EQ(frame.scan.size(), expected.scan.size());
    EXPECT_EQ(frame.scan.has_time(), i % 2 == 0);
    for (std::size_t k = 0; k < frame.scan.size(); ++k) {
      EXPECT_EQ(frame.scan.points[k].x, expected.scan.points[k].x);
      EXPECT_EQ(frame.scan.points[k].intensity, expected.scan.points[k].intensity);
      if (frame.scan.has_time()) {
        EXPECT_EQ(frame.scan.time[k], expected.scan.time[k]);
      }
    }
  }
}

TEST(Sequence, PgmImagesRoundTripAndAreFoundByTheReader) {
  testing::TempDir dir;
  std::mt19937 rng(5), rng_copy(5);
  const std::string seq = dir.File("seq");
  {
    SequenceWriter writer(seq, TwoCameraRig(), ImageFormat::kPgm);
    for (int i = 0; i < 2; ++i) writer.WriteFrame(MakeFrame(rng, TwoCameraRig(), i, 10.0 + 0.1 * i));
  }
  EXPECT_TRUE(fs::exists(seq + "/cam1/000001.pgm"));
  EXPECT_FALSE(fs::exists(seq + "/cam1/000001.png"));
  const SequenceReader reader(seq);
  EXPECT_EQ(reader.ImagePath(1, 1), seq + "/cam1/000001.pgm");
  for (int i = 0; i < 2; ++i) {
    const Frame expected = MakeFrame(rng_copy, TwoCameraRig(), i, 10.0 + 0.1 * i);
    const Frame frame = reader.ReadFrame(i);
    for (int c = 0; c < 2; ++c) EXPECT_EQ(cv::norm(frame.images[c], expected.images[c], cv::NORM_INF), 0.0);
  }
}

TEST(Sequence, ImageFormatNamesAreCheckedWithTheFlagNamed) {
  EXPECT_EQ(ParseImageFormat("png", "--image_format"), ImageFormat::kPng);
  EXPECT_EQ(ParseImageFormat("pgm", "--image_format"), ImageFormat::kPgm);
  EXPECT_EQ(ErrorOf([] { ParseImageFormat("tiff", "--image_format"); }),
            "--image_format: the image format must be png or pgm, not 'tiff'");
}

TEST(Sequence, ReadsGroundTruthWhenPresent) {
  testing::TempDir dir;
  std::mt19937 rng(2);
  const std::string seq = WriteSequence(dir, rng);
  std::ofstream(seq + "/groundtruth.tum") << "100.0 1 2 3 0 0 0 1\n100.2 1.5 2 3 0 0 0 1\n";
  const SequenceReader reader(seq);
  ASSERT_TRUE(reader.ground_truth().has_value());
  EXPECT_EQ(reader.ground_truth()->size(), 2u);
}

TEST(Sequence, EmptyScanRoundTrips) {
  testing::TempDir dir;
  WritePcdScan(LidarScan{}, dir.File("empty.pcd"));
  EXPECT_EQ(ReadPcdScan(dir.File("empty.pcd")).size(), 0u);
}

TEST(Sequence, NonDenseAsciiPcdDropsNaNPoints) {
  testing::TempDir dir;
  dir.Write("a.pcd",
            "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
            "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
            "1 2 3 4\nnan nan nan 0\n5 6 7 8\n");
  const LidarScan scan = ReadPcdScan(dir.File("a.pcd"));
  ASSERT_EQ(scan.size(), 2u);
  EXPECT_EQ(scan.points[1].z, 7.0f);
  dir.Write("b.pcd",
            "VERSION .7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
            "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3 4\n");
  EXPECT_THROW(ReadPcdScan(dir.File("b.pcd")), InputError);
  dir.Write("c.pcd",
            "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
            "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_THROW(ReadPcdScan(dir.File("c.pcd")), InputError);
}

TEST(Sequence, HostilePcdHeadersAreErrorsNotCrashes) {
  testing::TempDir dir;
  const std::string fields4 = "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"negative_size", "FIELDS x y z intensity pad\nSIZE 4 4 4 4 -16\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
                        "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n"},
      {"negative_count", "FIELDS pad x y z intensity\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT -5 1 1 1 1\n"
                         "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4 5\n"},
      {"overflow", fields4 + "WIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n"},
      {"huge_points", fields4 + "WIDTH 1000000000\nHEIGHT 1\nPOINTS 1000000000\nDATA binary\n"},
      {"bad_type", "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F Q\nCOUNT 1 1 1 1\n"
                   "WIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3 4\n"},
      {"no_newline", fields4 + "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary"},
      {"points_mismatch", fields4 + "WIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA binary\n"},
      {"unknown_data", fields4 + "WIDTH 0\nHEIGHT 1\nDATA zip\n"},
  };
  for (const auto& [name, text] : cases) {
    dir.Write(name + ".pcd", text);
    const std::string message = ErrorOf([&] { ReadPcdScan(dir.File(name + ".pcd")); });
    EXPECT_NE(message.find(name + ".pcd: "), std::string::npos) << name << ": " << message;
  }
}

TEST(Sequence, BadInputRaisesErrorsNamingTheFileAndTheFault) {
  testing::TempDir dir;
  std::mt19937 rng(3);
  const std::string seq = WriteSequence(dir, rng);

  EXPECT_NE(ErrorOf([&] { SequenceReader r(dir.File("nope")); }).find("nope: sequence folder does not exist"),
            std::string::npos);

  // A missing frame image, a corrupt image, a truncated scan.
  fs::remove(seq + "/cam1/000001.png");
  const SequenceReader reader(seq);
  EXPECT_NE(ErrorOf([&] { reader.ReadFrame(1); }).find("cam1/000001.png: image file does not exist"),
            std::string::npos);
  std::ofstream(seq + "/cam0/000002.png") << "garbage";
  EXPECT_NE(ErrorOf([&] { reader.ReadFrame(2); }).find("cam0/000002.png: cannot decode"), std::string::npos);
  {
    const std::string pcd = seq + "/lidar/000000.pcd";
    const auto size = fs::file_size(pcd);
    fs::resize_file(pcd, size - 100);
    EXPECT_NE(ErrorOf([&] { reader.ReadFrame(0); }).find("lidar/000000.pcd"), std::string::npos);
  }
  std::ofstream(seq + "/lidar/000002.pcd") << "not a pcd at all\n";
  std::mt19937 rng2(4);
  WriteGrayImage(MakeFrame(rng2, TwoCameraRig(), 2, 0).images[0], seq + "/cam0/000002.png");
  EXPECT_NE(ErrorOf([&] { reader.ReadFrame(2); }).find("lidar/000002.pcd"), std::string::npos);

  // An image whose size does not match the rig.
  WriteGrayImage(ImageF(10, 12, 0.0f), seq + "/cam0/000001.png");
  EXPECT_NE(ErrorOf([&] { reader.ReadFrame(1); }).find("cam0/000001.png: image is 12x10 but rig camera 'cam0' is 32x24"),
            std::string::npos);
  EXPECT_THROW(reader.ReadFrame(3), InputError);
}

TEST(Sequence, TolerantReadKeepsWhatIsThereAndNamesWhatIsNot) {
  testing::TempDir dir;
  std::mt19937 rng(3);
  const std::string seq = WriteSequence(dir, rng);
  fs::remove(seq + "/cam1/000001.png");
  std::ofstream(seq + "/lidar/000001.pcd") << "not a pcd at all\n";
  const SequenceReader reader(seq);
  const Frame whole = reader.ReadFrameTolerant(0);
  EXPECT_TRUE(whole.faults.empty());
  const Frame frame = reader.ReadFrameTolerant(1);
  ASSERT_EQ(frame.faults.size(), 2u);
  EXPECT_NE(frame.faults[0].find("cam1/000001.png: image file does not exist"), std::string::npos);
  EXPECT_NE(frame.faults[1].find("lidar/000001.pcd: "), std::string::npos);
  ASSERT_EQ(frame.images.size(), 2u);
  EXPECT_EQ(frame.images[0].cols, 32);  // the camera that has its image keeps it
  EXPECT_TRUE(frame.images[1].empty());
  EXPECT_EQ(frame.scan.size(), 0u);
  EXPECT_EQ(frame.index, whole.index + 1);
  // The strict read raises the first of them.
  EXPECT_EQ(ErrorOf([&] { reader.ReadFrame(1); }), frame.faults[0]);
  EXPECT_THROW(reader.ReadFrameTolerant(3), InputError);  // not a frame: still an error
}

TEST(Sequence, FramesCsvFaults) {
  testing::TempDir dir;
  struct Case {
    std::string name, text, fragment;
  };
  const std::vector<Case> cases = {
      {"header", "idx,time\n0,1.0\n", "line 1"},
      {"decreasing", "index,timestamp\n0,1.0\n1,0.9\n", "line 3: timestamp does not increase"},
      {"duplicate", "index,timestamp\n0,1.0\n1,1.0\n", "line 3: timestamp does not increase"},
      {"index", "index,timestamp\n3,1.0\n2,2.0\n", "line 3: index does not increase"},
      {"garbage", "index,timestamp\n0,abc\n", "line 2: not numbers"},
      {"columns", "index,timestamp\n0,1.0,5\n", "line 2"},
      {"nan", "index,timestamp\n0,nan\n", "line 2: timestamp is not finite"},
      {"empty", "index,timestamp\n", "no frames"},
  };
  for (const Case& c : cases) {
    dir.Write(c.name + ".csv", c.text);
    const std::string message = ErrorOf([&] { ReadFramesCsv(dir.File(c.name + ".csv")); });
    EXPECT_NE(message.find(c.name + ".csv: " + c.fragment), std::string::npos) << c.name << ": " << message;
  }
}

TEST(Sequence, RigFaultsSurfaceThroughTheReader) {
  testing::TempDir dir;
  std::mt19937 rng(5);
  const std::string seq = WriteSequence(dir, rng);
  std::string rig_text;
  {
    std::ifstream in(seq + "/rig.yaml");
    rig_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  std::string with_typo = rig_text;
  with_typo.replace(with_typo.find("fy:"), 3, "fyy: 1\n    fy:");
  std::ofstream(seq + "/rig.yaml") << with_typo;
  EXPECT_NE(ErrorOf([&] { SequenceReader r(seq); }).find("unknown key(s) 'fyy'"), std::string::npos);
  std::string with_nan = rig_text;
  with_nan.replace(with_nan.find("cx: "), 4, "cx: .nan #");
  std::ofstream(seq + "/rig.yaml") << with_nan;
  EXPECT_NE(ErrorOf([&] { SequenceReader r(seq); }).find("rig.yaml: cameras[0]: key 'cx' is not finite"),
            std::string::npos);
  fs::remove(seq + "/rig.yaml");
  EXPECT_NE(ErrorOf([&] { SequenceReader r(seq); }).find("rig.yaml: cannot open"), std::string::npos);
}

TEST(Sequence, WriterRejectsWrongSizesAndOrder) {
  testing::TempDir dir;
  std::mt19937 rng(6);
  SequenceWriter writer(dir.File("seq"), TwoCameraRig());
  Frame frame = MakeFrame(rng, TwoCameraRig(), 5, 1.0);
  writer.WriteFrame(frame);
  EXPECT_THROW(writer.WriteFrame(frame), InputError);  // same index again
  frame.index = 6;
  frame.timestamp = 2.0;
  frame.images[1] = ImageF(5, 5, 0.0f);
  EXPECT_THROW(writer.WriteFrame(frame), InputError);
}

}  // namespace
}  // namespace pdlvo
