#include "io/kitti_raw_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include "common/errors.h"
#include "image/image.h"
#include "io/kitti_calibration.h"
#include "io/kitti_oxts.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

constexpr int kKittiCameras = 4;
constexpr double kKittiRateHz = 10.0;
constexpr std::size_t kRecordBytes = 16;  // float32 x, y, z, reflectance

std::string TenDigits(int number) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%010d", number);
  return buffer;
}

std::string CameraFolder(int kitti_camera) { return "image_0" + std::to_string(kitti_camera); }

// The numbers of the files named <10 digits><extension> in `folder`, sorted.
std::vector<int> NumberedFiles(const fs::path& folder, const std::string& extension) {
  std::vector<int> numbers;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != extension || stem.size() != 10 ||
        !std::all_of(stem.begin(), stem.end(), [](unsigned char c) { return std::isdigit(c); }))
      continue;
    numbers.push_back(std::stoi(stem));
  }
  std::sort(numbers.begin(), numbers.end());
  return numbers;
}

float LittleEndianFloat(const unsigned char* bytes) {
  const std::uint32_t bits = static_cast<std::uint32_t>(bytes[0]) | (static_cast<std::uint32_t>(bytes[1]) << 8) |
                             (static_cast<std::uint32_t>(bytes[2]) << 16) |
                             (static_cast<std::uint32_t>(bytes[3]) << 24);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Days from 1970-01-01 to a proleptic Gregorian date (H. Hinnant's algorithm).
long long DaysFromCivil(long long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

std::string FindCalibDir(const std::string& dir, const std::string& calib_dir) {
  if (!calib_dir.empty()) {
    if (!fs::is_directory(calib_dir)) throw FileError(calib_dir, "calibration folder does not exist");
    return calib_dir;
  }
  for (const fs::path& candidate : {fs::path(dir), fs::path(dir).parent_path()})
    if (fs::exists(candidate / "calib_cam_to_cam.txt")) return candidate.string();
  throw FileError(dir, "no calib_cam_to_cam.txt in this folder or its parent (give the calibration folder)");
}

}  // namespace

LidarScan ReadKittiVelodyneBin(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, fs::exists(path) ? "cannot open scan file" : "scan file does not exist");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return ParseKittiVelodyneBin(bytes, path);
}

LidarScan ParseKittiVelodyneBin(const std::string& bytes, const std::string& path) {
  if (bytes.size() % kRecordBytes != 0)
    throw FileError(path, "truncated KITTI scan: " + std::to_string(bytes.size()) +
                              " bytes is not a whole number of 16-byte records (float32 x y z reflectance)");
  LidarScan scan;
  const std::size_t n = bytes.size() / kRecordBytes;
  scan.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto* record = reinterpret_cast<const unsigned char*>(bytes.data()) + i * kRecordBytes;
    pcl::PointXYZI p;
    p.x = LittleEndianFloat(record);
    p.y = LittleEndianFloat(record + 4);
    p.z = LittleEndianFloat(record + 8);
    p.intensity = LittleEndianFloat(record + 12);
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.intensity))
      throw FileError(path, "non-finite value in record " + std::to_string(i));
    scan.points.push_back(p);
  }
  return scan;
}

double ParseKittiTimestamp(const std::string& text, const std::string& where) {
  static const std::regex kFormat(R"(^(\d{4})-(\d{2})-(\d{2}) (\d{2}):(\d{2}):(\d{2})(\.\d+)?[ \t\r]*$)");
  std::smatch m;
  const auto field = [&m](int i) { return std::stoi(m[i].str()); };
  if (!std::regex_match(text, m, kFormat) || field(2) < 1 || field(2) > 12 || field(3) < 1 || field(3) > 31 ||
      field(4) > 23 || field(5) > 59 || field(6) > 60)
    throw InputError(where + "expected a time 'YYYY-MM-DD HH:MM:SS.fraction', got '" + text + "'");
  const long long days = DaysFromCivil(field(1), static_cast<unsigned>(field(2)), static_cast<unsigned>(field(3)));
  const double fraction = m[7].matched ? std::stod("0" + m[7].str()) : 0.0;
  return static_cast<double>(days * 86400LL + field(4) * 3600LL + field(5) * 60LL + field(6)) + fraction;
}

std::vector<double> ReadKittiTimestamps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "cannot open timestamps file");
  std::vector<double> times;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ": line " + std::to_string(number) + ": ";
    times.push_back(ParseKittiTimestamp(line, where));
    if (times.size() > 1 && times.back() <= times[times.size() - 2]) throw InputError(where + "time does not increase");
  }
  if (times.empty()) throw FileError(path, "no timestamps");
  return times;
}

KittiRawReader::KittiRawReader(const std::string& dir, const KittiOptions& options) : dir_(dir) {
  if (!fs::is_directory(dir)) throw FileError(dir, "KITTI folder does not exist");
  const fs::path root(dir);
  if (options.cameras.empty()) {
    for (int k = 0; k < kKittiCameras; ++k)
      if (fs::is_directory(root / CameraFolder(k) / "data")) kitti_cameras_.push_back(k);
    if (kitti_cameras_.empty()) throw FileError(dir, "no camera folder image_00/data .. image_03/data");
  } else {
    for (int k : options.cameras) {
      if (k < 0 || k >= kKittiCameras)
        throw FileError(dir, "KITTI camera " + std::to_string(k) + " does not exist (cameras are 0..3)");
      if (std::count(options.cameras.begin(), options.cameras.end(), k) > 1)
        throw FileError(dir, "KITTI camera " + std::to_string(k) + " is asked for twice");
      if (!fs::is_directory(root / CameraFolder(k) / "data"))
        throw FileError((root / CameraFolder(k) / "data").string(), "camera folder does not exist");
      kitti_cameras_.push_back(k);
    }
  }
  const fs::path scans = root / "velodyne_points" / "data";
  if (!fs::is_directory(scans)) throw FileError(scans.string(), "scan folder does not exist");
  for (int number : NumberedFiles(scans, ".bin")) stamps_.push_back(FrameStamp{number, 0.0});
  if (stamps_.empty()) throw FileError(scans.string(), "no scans (%010d.bin)");
  for (std::size_t c = 0; c < kitti_cameras_.size(); ++c)
    for (const FrameStamp& stamp : stamps_) {
      const std::string image = ImagePath(static_cast<int>(c), stamp.index);
      if (!fs::exists(image)) throw FileError(image, "image file does not exist (the frame has a scan)");
    }

  const std::string calib_dir = FindCalibDir(dir, options.calib_dir);
  const KittiCalibFile cam_to_cam((fs::path(calib_dir) / "calib_cam_to_cam.txt").string());
  const Eigen::Isometry3d T_cam0_velo =
      KittiRigidTransform(KittiCalibFile((fs::path(calib_dir) / "calib_velo_to_cam.txt").string()));
  for (std::size_t c = 0; c < kitti_cameras_.size(); ++c) {
    const KittiRectifiedCamera camera = ReadKittiRectifiedCamera(cam_to_cam, kitti_cameras_[c], T_cam0_velo);
    RigCamera rig_camera;
    rig_camera.name = CameraFolder(kitti_cameras_[c]);
    rig_camera.intrinsics = camera.intrinsics;
    rig_camera.T_cam_body = camera.T_cam_velo;
    if (rig_camera.intrinsics.width == 0) {  // no S_rect_0k: the first image tells the size
      const ImageF first = ReadGrayImage(ImagePath(static_cast<int>(c), stamps_.front().index));
      rig_camera.intrinsics.width = first.cols;
      rig_camera.intrinsics.height = first.rows;
    }
    rig_.cameras.push_back(rig_camera);
  }
  rig_.description =
      "KITTI raw, rectified cameras; body = Velodyne HDL-64E frame (x forward, y left, z up); "
      "LiDAR = body";
  ReadTimestamps();
  if (fs::is_directory(root / "oxts" / "data")) ReadGroundTruth(calib_dir);
}

void KittiRawReader::ReadTimestamps() {
  const fs::path root(dir_);
  for (const fs::path& file :
       {root / CameraFolder(kitti_cameras_.front()) / "timestamps.txt", root / "velodyne_points" / "timestamps.txt"}) {
    if (!fs::exists(file)) continue;
    const std::vector<double> times = ReadKittiTimestamps(file.string());
    if (stamps_.back().index >= static_cast<int>(times.size()))
      throw FileError(file.string(), "has " + std::to_string(times.size()) + " times but there is a frame " +
                                         std::to_string(stamps_.back().index));
    for (FrameStamp& stamp : stamps_) stamp.timestamp = times[stamp.index];
    time_source_ = fs::relative(file, root).string();
    return;
  }
  for (FrameStamp& stamp : stamps_) stamp.timestamp = stamp.index / kKittiRateHz;
  time_source_ = "10 Hz";
  warnings_.push_back(dir_ + ": no " + CameraFolder(kitti_cameras_.front()) +
                      "/timestamps.txt or velodyne_points/timestamps.txt: frames at 10 Hz, t = 0.1 s * number");
}

void KittiRawReader::ReadGroundTruth(const std::string& calib_dir) {
  const std::string imu_to_velo = (fs::path(calib_dir) / "calib_imu_to_velo.txt").string();
  if (!fs::exists(imu_to_velo)) throw FileError(imu_to_velo, "does not exist, and the ground truth in oxts/ needs it");
  const Eigen::Isometry3d T_velo_imu = KittiRigidTransform(KittiCalibFile(imu_to_velo));
  std::vector<OxtsPacket> packets;
  for (const FrameStamp& stamp : stamps_)
    packets.push_back(ReadOxtsPacket((fs::path(dir_) / "oxts" / "data" / (TenDigits(stamp.index) + ".txt")).string()));
  const std::vector<Eigen::Isometry3d> T_imu0_imu = OxtsImuPoses(packets);
  Trajectory trajectory;
  for (std::size_t i = 0; i < stamps_.size(); ++i)
    trajectory.push_back(StampedPose{stamps_[i].timestamp, T_velo_imu * T_imu0_imu[i] * T_velo_imu.inverse()});
  ground_truth_ = trajectory;
}

std::string KittiRawReader::ImagePath(int camera, int number) const {
  return (fs::path(dir_) / CameraFolder(kitti_cameras_.at(camera)) / "data" / (TenDigits(number) + ".png")).string();
}

std::string KittiRawReader::ScanPath(int number) const {
  return (fs::path(dir_) / "velodyne_points" / "data" / (TenDigits(number) + ".bin")).string();
}

Frame KittiRawReader::ReadFrameTolerant(int i) const {
  CheckFramePosition(dir_, i, num_frames());
  Frame frame;
  frame.index = stamps_[i].index;
  frame.timestamp = stamps_[i].timestamp;
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    frame.images.push_back(LoadOrRecordFault(
        [&] {
          const std::string path = ImagePath(c, frame.index);
          ImageF image = ReadGrayImage(path);
          CheckImageSize(image, rig_.cameras[c], path);
          return image;
        },
        &frame.faults));
  }
  frame.scan = LoadOrRecordFault([&] { return ReadKittiVelodyneBin(ScanPath(frame.index)); }, &frame.faults);
  return frame;
}

std::string KittiRawReader::Description() const {
  std::string cameras;
  for (const RigCamera& camera : rig_.cameras)
    cameras += (cameras.empty() ? "" : ", ") + camera.name + " (" + std::to_string(camera.intrinsics.width) + "x" +
               std::to_string(camera.intrinsics.height) + ")";
  return "KITTI raw " + dir_ + ": " + std::to_string(num_frames()) + " frames, cameras " + cameras + ", times " +
         time_source_ + ", " + (ground_truth_ ? "ground truth from oxts/" : "no ground truth (no oxts/)") +
         ", body = Velodyne frame";
}

}  // namespace pdlvo
