// Round trips of the NCLT writer. Everything written is decoded here with code
// of its own (SSC math, record layout, map format), not with the writer's.
#include "synthetic/nclt_writer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "camera/rig.h"
#include "common/errors.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo::synthetic {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kBase = 1326031200000000;
const char* const kSession = "2012-01-08";

// --- Independent decoding helpers -------------------------------------------

// NCLT's ssc_to_homo written out entry by entry; angles in degrees or radians.
Eigen::Isometry3d Ssc(const std::vector<double>& s, bool degrees) {
  const double d = degrees ? M_PI / 180.0 : 1.0;
  const double sr = std::sin(d * s[3]), cr = std::cos(d * s[3]);
  const double sp = std::sin(d * s[4]), cp = std::cos(d * s[4]);
  const double sh = std::sin(d * s[5]), ch = std::cos(d * s[5]);
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  H(0, 0) = ch * cp;
  H(0, 1) = -sh * cr + ch * sp * sr;
  H(0, 2) = sh * sr + ch * sp * cr;
  H(1, 0) = sh * cp;
  H(1, 1) = ch * cr + sh * sp * sr;
  H(1, 2) = -ch * sr + sh * sp * cr;
  H(2, 0) = -sp;
  H(2, 1) = cp * sr;
  H(2, 2) = cp * cr;
  H(0, 3) = s[0];
  H(1, 3) = s[1];
  H(2, 3) = s[2];
  Eigen::Isometry3d T;
  T.matrix() = H;
  return T;
}

std::vector<double> SplitNumbers(const std::string& line) {
  std::vector<double> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stod(item));
  return out;
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct RawModel {
  Eigen::Matrix3d K;
  Eigen::Isometry3d T_c_body;  // body -> raw camera
};

// What an NCLT tool does: K_cam, x_lb3_c and x_body_lb3.
RawModel ReadRawModel(const std::string& dir, int k) {
  const std::string params = dir + "/cam_params/";
  RawModel m;
  const std::vector<std::string> rows = Lines(params + "K_cam" + std::to_string(k) + ".csv");
  EXPECT_EQ(rows.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    const std::vector<double> v = SplitNumbers(rows.at(r));
    EXPECT_EQ(v.size(), 3u);
    for (int c = 0; c < 3; ++c) m.K(r, c) = v.at(c);
  }
  const std::vector<std::string> x = Lines(params + "x_lb3_c" + std::to_string(k) + ".csv");
  EXPECT_EQ(x.size(), 1u);
  const Eigen::Isometry3d T_lb3_c = Ssc(SplitNumbers(x.at(0)), true);
  const Eigen::Isometry3d T_body_lb3 = Ssc({0.035, 0.002, -1.23, -179.93, -0.23, 0.50}, true);
  m.T_c_body = T_lb3_c.inverse() * T_body_lb3.inverse();
  return m;
}

Eigen::Vector2d ProjectRaw(const RawModel& m, const Eigen::Vector3d& p_body) {
  const Eigen::Vector3d h = m.K * (m.T_c_body * p_body);
  return h.head<2>() / h.z();
}

struct Record {
  Eigen::Vector3d p;
  int intensity;
  int laser_id;
};

std::vector<Record> ReadVelodyneSync(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes.size() % 8, 0u);
  std::vector<Record> out;
  for (std::size_t i = 0; i + 8 <= bytes.size(); i += 8) {
    Record r;
    for (int a = 0; a < 3; ++a) {
      const int raw = bytes[i + 2 * a] | (bytes[i + 2 * a + 1] << 8);
      r.p[a] = raw * 0.005 - 100.0;
    }
    r.intensity = bytes[i + 6];
    r.laser_id = bytes[i + 7];
    out.push_back(r);
  }
  return out;
}

// --- Fixtures ---------------------------------------------------------------

// Two horizontal cameras like NCLT's upright ones (optical axis on the horizon,
// image y along body +z = down) and a third in a general orientation; upright
// images are 40 wide and 30 high (raw: 30 x 40).
Rig TestRig() {
  Rig rig;
  const Eigen::Matrix3d R_body_cam_forward = (Eigen::Matrix3d() << 0, 0, 1, 1, 0, 0, 0, 1, 0).finished();
  const double yaws[] = {0.0, 1.3};
  for (int c = 0; c < 3; ++c) {
    RigCamera cam;
    cam.name = "cam" + std::to_string(c);
    cam.intrinsics = PinholeCamera{40, 30, 31.0 + c, 29.0 - c, 18.3 + c, 15.9 - 0.5 * c};
    Eigen::Matrix3d R_body_cam;
    if (c < 2)
      R_body_cam = Eigen::AngleAxisd(yaws[c], Eigen::Vector3d::UnitZ()) * R_body_cam_forward;
    else
      R_body_cam = SO3Exp(Eigen::Vector3d(0.4, -0.7, 2.1));
    const Eigen::Isometry3d T_body_cam = MakeIsometry(R_body_cam, Eigen::Vector3d(0.05 * c, -0.03, -0.5));
    cam.T_cam_body = T_body_cam.inverse();
    rig.cameras.push_back(cam);
  }
  rig.T_body_lidar = MakeIsometry(SO3Exp(Eigen::Vector3d(0.01, -0.02, 0.3)), Eigen::Vector3d(0.1, 0.0, -0.8));
  return rig;
}

Frame RandomFrame(const Rig& rig, double timestamp, std::mt19937& rng) {
  Frame frame;
  frame.timestamp = timestamp;
  std::uniform_real_distribution<float> value(-5.0f, 260.0f);
  for (const RigCamera& cam : rig.cameras) {
    ImageF image(cam.intrinsics.height, cam.intrinsics.width);
    for (auto& px : image) px = value(rng);
    frame.images.push_back(image);
  }
  std::uniform_real_distribution<float> coord(-60.0f, 60.0f), unit(0.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    pcl::PointXYZI p;
    p.x = coord(rng);
    p.y = coord(rng);
    p.z = 0.1f * coord(rng);
    p.intensity = unit(rng);
    frame.scan.points.push_back(p);
  }
  return frame;
}

Eigen::Isometry3d RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  return MakeIsometry(SO3Exp(Eigen::Vector3d(0.3 * d(rng), 0.3 * d(rng), 3.0 * d(rng))),
                      Eigen::Vector3d(100 * d(rng), 100 * d(rng), 5 * d(rng)));
}

// --- Tests ------------------------------------------------------------------

TEST(NcltWriter, ImagesAreRotatedCounterclockwise8BitTiffs) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  std::mt19937 rng(1);
  const Frame frame = RandomFrame(rig, 0.25, rng);
  NcltWriter writer(tmp.path(), rig, kSession);
  writer.WriteFrame(frame, Eigen::Isometry3d::Identity());
  const std::int64_t utime = kBase + 250000;
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const std::string path =
        tmp.path() + "/" + kSession + "/lb3/Cam" + std::to_string(c + 1) + "/" + std::to_string(utime) + ".tiff";
    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(raw.empty()) << path;
    ASSERT_EQ(raw.type(), CV_8UC1);
    const int W = rig.cameras[c].intrinsics.width, H = rig.cameras[c].intrinsics.height;
    ASSERT_EQ(raw.cols, H);
    ASSERT_EQ(raw.rows, W);
    cv::Mat1b expected(H, W);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u)
        expected(v, u) = static_cast<uchar>(std::min(255.0, std::max(0.0, std::round(static_cast<double>(frame.images[c](v, u))))));
    cv::Mat upright;
    cv::rotate(raw, upright, cv::ROTATE_90_CLOCKWISE);
    EXPECT_EQ(cv::norm(upright, expected, cv::NORM_INF), 0.0);
    // The pixel relation stated in the header: raw(v_raw, u_raw) = upright(u_raw, W - 1 - v_raw).
    for (int v_raw = 0; v_raw < raw.rows; ++v_raw)
      for (int u_raw = 0; u_raw < raw.cols; ++u_raw)
        ASSERT_EQ(raw.at<uchar>(v_raw, u_raw), expected(u_raw, W - 1 - v_raw));
  }
}

TEST(NcltWriter, RawModelProjectsWhereTheUprightModelDoes) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  NcltWriter writer(tmp.path(), rig, kSession);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> pix(0.0, 1.0), depth(0.5, 40.0);
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const RigCamera& cam = rig.cameras[c];
    const RawModel raw = ReadRawModel(tmp.path(), c + 1);
    const int W = cam.intrinsics.width;
    EXPECT_EQ(raw.K(2, 2), 1.0);
    EXPECT_EQ(raw.K(0, 1), 0.0);
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d up(pix(rng) * (W - 1), pix(rng) * (cam.intrinsics.height - 1));
      const Eigen::Vector3d p_body = cam.T_cam_body.inverse() * cam.intrinsics.Unproject(up, depth(rng));
      ASSERT_GT((raw.T_c_body * p_body).z(), 0.0);
      const Eigen::Vector2d r = ProjectRaw(raw, p_body);
      EXPECT_NEAR(r.x(), up.y(), 1e-6);
      EXPECT_NEAR(r.y(), W - 1 - up.x(), 1e-6);
    }
  }
}

TEST(NcltWriter, BrightPixelLandsAtTheRawProjection) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  NcltWriter writer(tmp.path(), rig, kSession);
  Frame frame;
  frame.timestamp = 3.0;
  std::vector<Eigen::Vector3d> points;
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const RigCamera& cam = rig.cameras[c];
    ImageF image(cam.intrinsics.height, cam.intrinsics.width, 0.0f);
    const Eigen::Vector2d up(7 + 3 * c, 21 - 2 * c);
    image(static_cast<int>(up.y()), static_cast<int>(up.x())) = 255.0f;
    frame.images.push_back(image);
    points.push_back(cam.T_cam_body.inverse() * cam.intrinsics.Unproject(up, 6.0));
  }
  writer.WriteFrame(frame, Eigen::Isometry3d::Identity());
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const cv::Mat raw =
        cv::imread(writer.ImagePath(c, NcltWriter::Utime(3.0)), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(raw.empty());
    cv::Point max_at;
    cv::minMaxLoc(raw, nullptr, nullptr, nullptr, &max_at);
    const Eigen::Vector2d r = ProjectRaw(ReadRawModel(tmp.path(), c + 1), points[c]);
    EXPECT_NEAR(r.x(), max_at.x, 1e-6) << "camera " << c;
    EXPECT_NEAR(r.y(), max_at.y, 1e-6) << "camera " << c;
  }
}

TEST(NcltWriter, VelodyneSyncDecodesToBodyPoints) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  NcltWriter writer(tmp.path(), rig, kSession);
  std::mt19937 rng(3);
  Frame frame = RandomFrame(rig, 1.0, rng);
  // Points that leave [-100, 100] m in the body frame, and a non-finite one.
  const Eigen::Isometry3d T_lidar_body = rig.T_body_lidar.inverse();
  for (const Eigen::Vector3d& p_body : {Eigen::Vector3d(100.5, 0, 0), Eigen::Vector3d(0, -101, 0),
                                        Eigen::Vector3d(3, 4, 150)}) {
    const Eigen::Vector3d p = T_lidar_body * p_body;
    pcl::PointXYZI q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    q.intensity = 0.5f;
    frame.scan.points.push_back(q);
  }
  pcl::PointXYZI nan_point;
  nan_point.x = std::numeric_limits<float>::quiet_NaN();
  nan_point.y = nan_point.z = 1.0f;
  nan_point.intensity = 0.1f;
  frame.scan.points.push_back(nan_point);
  frame.scan.points[0].intensity = 1.7f;  // saturates
  writer.WriteFrame(frame, Eigen::Isometry3d::Identity());

  const std::vector<Record> records = ReadVelodyneSync(writer.ScanPath(NcltWriter::Utime(1.0)));
  ASSERT_EQ(records.size(), 500u);  // the 500 in-range points, in order
  for (std::size_t i = 0; i < records.size(); ++i) {
    const pcl::PointXYZI& q = frame.scan.points[i];
    const Eigen::Vector3d p_body = rig.T_body_lidar * Eigen::Vector3d(q.x, q.y, q.z);
    EXPECT_LT((records[i].p - p_body).norm(), 0.005) << i;
    EXPECT_LE((records[i].p - p_body).cwiseAbs().maxCoeff(), 0.0025 + 1e-9) << i;
    const int expected_intensity = static_cast<int>(std::lround(255.0 * std::min(1.0f, q.intensity)));
    EXPECT_EQ(records[i].intensity, expected_intensity) << i;
    EXPECT_EQ(records[i].laser_id, 0);
  }
}

TEST(NcltWriter, GroundTruthAndUtimeNaming) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  const std::vector<double> stamps = {0.0, 0.1, 1.2345674, 1.2345676, 37.5};
  std::vector<Eigen::Isometry3d> poses;
  {
    NcltWriter writer(tmp.path(), rig, kSession);
    std::mt19937 rng(4);
    for (double t : stamps) {
      poses.push_back(RandomPose(rng));
      writer.WriteFrame(RandomFrame(rig, t, rng), poses.back());
    }
  }
  std::set<std::string> expected_names;
  std::vector<std::int64_t> expected_utimes;
  for (double t : stamps) {
    expected_utimes.push_back(kBase + static_cast<std::int64_t>(std::llround(t * 1e6)));
    expected_names.insert(std::to_string(expected_utimes.back()));
  }
  EXPECT_EQ(expected_utimes[2], kBase + 1234567);
  EXPECT_EQ(expected_utimes[3], kBase + 1234568);

  const fs::path session = fs::path(tmp.path()) / kSession;
  auto stems = [](const fs::path& folder, const std::string& ext) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder)) {
      EXPECT_EQ(entry.path().extension().string(), ext);
      names.insert(entry.path().stem().string());
    }
    return names;
  };
  for (int k = 1; k <= rig.num_cameras(); ++k)
    EXPECT_EQ(stems(session / "lb3" / ("Cam" + std::to_string(k)), ".tiff"), expected_names);
  EXPECT_FALSE(fs::exists(session / "lb3" / ("Cam" + std::to_string(rig.num_cameras() + 1))));
  EXPECT_EQ(stems(session / "velodyne_sync", ".bin"), expected_names);

  const std::vector<std::string> lines = Lines((session / "groundtruth_2012-01-08.csv").string());
  ASSERT_EQ(lines.size(), stamps.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string utime_text = lines[i].substr(0, lines[i].find(','));
    EXPECT_EQ(utime_text, std::to_string(expected_utimes[i]));
    const std::vector<double> v = SplitNumbers(lines[i]);
    ASSERT_EQ(v.size(), 7u);
    const Eigen::Isometry3d T = Ssc({v[1], v[2], v[3], v[4], v[5], v[6]}, false);  // radians
    EXPECT_LT((T.matrix() - poses[i].matrix()).cwiseAbs().maxCoeff(), 1e-6) << i;
  }
}

TEST(NcltWriter, UndistortionMapsAreIdentityOfTheRawSize) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  NcltWriter writer(tmp.path(), rig, kSession);
  for (int c = 0; c < rig.num_cameras(); ++c) {
    // Raw size: 30 wide, 40 high.
    const std::string path = tmp.path() + "/cam_params/U2D_Cam" + std::to_string(c + 1) + "_30X40.txt";
    const std::vector<std::string> lines = Lines(path);
    ASSERT_EQ(lines.size(), 1u + 30 * 40) << path;
    // Header as NCLT's undistort.py reads it: keep digits and commas, split at commas.
    const std::string digits = std::regex_replace(lines[0], std::regex("[^0-9,]"), "");
    EXPECT_EQ(digits, "30,40");
    std::size_t row = 1;
    for (int v = 0; v < 40; ++v) {
      for (int u = 0; u < 30; ++u, ++row) {
        std::istringstream in(lines[row]);
        int a, b;
        double c_v, c_u;
        ASSERT_TRUE(in >> a >> b >> c_v >> c_u) << lines[row];
        EXPECT_EQ(a, v);
        EXPECT_EQ(b, u);
        EXPECT_EQ(c_v, v);
        EXPECT_EQ(c_u, u);
      }
    }
  }
}

TEST(NcltWriter, EmptyImageWritesNoFile) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  NcltWriter writer(tmp.path(), rig, kSession);
  std::mt19937 rng(5);
  Frame frame = RandomFrame(rig, 2.0, rng);
  frame.images[1] = ImageF();
  writer.WriteFrame(frame, Eigen::Isometry3d::Identity());
  const std::int64_t utime = NcltWriter::Utime(2.0);
  EXPECT_TRUE(fs::exists(writer.ImagePath(0, utime)));
  EXPECT_FALSE(fs::exists(writer.ImagePath(1, utime)));
  EXPECT_TRUE(fs::exists(writer.ImagePath(2, utime)));
}

TEST(NcltWriter, BadInputRaisesInputError) {
  testing::TempDir tmp;
  const Rig rig = TestRig();
  std::mt19937 rng(6);
  {
    NcltWriter writer(tmp.File("a"), rig, kSession);
    writer.WriteFrame(RandomFrame(rig, 1.0, rng), Eigen::Isometry3d::Identity());
    // Same utime (rounds to the same microsecond).
    EXPECT_THROW(writer.WriteFrame(RandomFrame(rig, 1.0000002, rng), Eigen::Isometry3d::Identity()), InputError);
    Frame too_few = RandomFrame(rig, 2.0, rng);
    too_few.images.pop_back();
    EXPECT_THROW(writer.WriteFrame(too_few, Eigen::Isometry3d::Identity()), InputError);
    Frame wrong_size = RandomFrame(rig, 3.0, rng);
    wrong_size.images[0] = ImageF(10, 10, 0.0f);
    EXPECT_THROW(writer.WriteFrame(wrong_size, Eigen::Isometry3d::Identity()), InputError);
  }
  // A folder that cannot be created (a file is in the way): the message names it.
  tmp.Write("blocker", "x");
  try {
    NcltWriter writer(tmp.File("blocker") + "/out", rig, kSession);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("blocker"), std::string::npos) << e.what();
  }
}

// The shipped NCLT rig (upright ethz-asl calibration) written out must give
// raw-camera extrinsics close to NCLT's own x_lb3_c<k>.csv (an independent
// calibration of the same cameras): this checks the rotation direction against
// the real dataset: the two calibrations differ by 1-3 degrees, the opposite
// rotation (cv::ROTATE_90_CLOCKWISE for raw images) would be 180 degrees off.
TEST(NcltWriter, ShippedRigMatchesNcltCalibration) {
  PDLVO_NEEDS_SHARED_DATA("calibration/nclt_x_lb3_c1.csv");
  testing::TempDir tmp;
  const Rig rig = ReadRigYaml(PDLVO_DATA_DIR "/rigs/nclt_ladybug3_ds2.yaml");
  ASSERT_EQ(rig.num_cameras(), 5);
  NcltWriter writer(tmp.path(), rig, kSession);
  for (int k = 1; k <= 5; ++k) {
    const std::vector<std::string> ours = Lines(tmp.path() + "/cam_params/x_lb3_c" + std::to_string(k) + ".csv");
    const std::vector<std::string> real =
        Lines(PDLVO_SHARED_DIR "/data/calibration/nclt_x_lb3_c" + std::to_string(k) + ".csv");
    ASSERT_EQ(ours.size(), 1u);
    ASSERT_EQ(real.size(), 1u);
    const Eigen::Isometry3d T_ours = Ssc(SplitNumbers(ours[0]), true);
    const Eigen::Isometry3d T_real = Ssc(SplitNumbers(real[0]), true);
    const double angle_deg =
        Eigen::AngleAxisd(T_ours.linear().transpose() * T_real.linear()).angle() * 180.0 / M_PI;
    std::printf("Cam%d: rotation between our x_lb3_c and NCLT's: %.2f deg\n", k, angle_deg);
    EXPECT_LT(angle_deg, 5.0) << "Cam" << k;
  }
}

}  // namespace
}  // namespace pdlvo::synthetic
