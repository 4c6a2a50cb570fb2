#include "synthetic/nclt_writer.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "common/errors.h"
#include "geometry/xyz_rpy_pose.h"
#include "image/image.h"

namespace pdlvo::synthetic {

namespace fs = std::filesystem;

namespace {

void MakeFolder(const fs::path& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) throw FileError(path.string(), "cannot create folder: " + error.message());
}

// Writes text to a new file (truncated), checking every step.
void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc | std::ios::binary);
  if (!out) throw FileError(path, "cannot open for writing");
  out << text;
  out.close();
  if (!out) throw FileError(path, "write failed");
}

std::string Format(const char* format, double a, double b, double c) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, format, a, b, c);
  return buffer;
}

// metres -> NCLT's uint16 raw value, or nothing when out of [-100, 100] m.
std::optional<std::uint16_t> EncodeCoordinate(double metres) {
  if (!std::isfinite(metres) || metres < -100.0 || metres > 100.0) return std::nullopt;
  const long raw = std::lround((metres - NcltWriter::kLidarOffset) / NcltWriter::kLidarScale);
  return static_cast<std::uint16_t>(std::clamp(raw, 0L, 65535L));
}

void PutUint16(std::uint16_t value, char* out) {
  out[0] = static_cast<char>(value & 0xff);  // little-endian whatever the host
  out[1] = static_cast<char>(value >> 8);
}

}  // namespace

NcltWriter::NcltWriter(const std::string& dir, const Rig& rig, const std::string& session)
    : dir_(dir), session_(session), rig_(rig) {
  if (session.empty()) throw FileError(dir, "empty NCLT session name");
  const fs::path root = fs::path(dir) / session;
  for (int c = 0; c < rig.num_cameras(); ++c) MakeFolder(root / "lb3" / ("Cam" + std::to_string(c + 1)));
  MakeFolder(root / "velodyne_sync");
  MakeFolder(CamParamsDir());
  for (int c = 0; c < rig.num_cameras(); ++c) WriteCamParams(c);
  const std::string gt = GroundTruthPath();
  ground_truth_.open(gt, std::ios::trunc);
  if (!ground_truth_) throw FileError(gt, "cannot open for writing");
}

std::int64_t NcltWriter::Utime(double timestamp) { return std::llround(timestamp * 1e6) + kUtimeBase; }

Eigen::Isometry3d NcltWriter::T_body_lb3() {
  Vector6d x_body_lb3;
  x_body_lb3 << 0.035, 0.002, -1.23, -179.93, -0.23, 0.50;
  return XyzRpyDegreesToIsometry(x_body_lb3);
}

Eigen::Matrix3d NcltWriter::R_upright_raw() {
  Eigen::Matrix3d R;
  // Columns are the raw axes in the upright frame: x_raw = +y_up, y_raw = -x_up.
  R << 0, -1, 0,  //
      1, 0, 0,    //
      0, 0, 1;
  return R;
}

PinholeCamera NcltWriter::RawCamera(const PinholeCamera& upright) {
  PinholeCamera raw;
  raw.width = upright.height;
  raw.height = upright.width;
  raw.fx = upright.fy;
  raw.fy = upright.fx;
  raw.cx = upright.cy;
  raw.cy = upright.width - 1 - upright.cx;
  return raw;
}

Eigen::Isometry3d NcltWriter::T_lb3_raw(const RigCamera& camera) {
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = R_upright_raw();
  return T_body_lb3().inverse() * camera.T_cam_body.inverse() * R;
}

std::string NcltWriter::ImagePath(int camera, std::int64_t utime) const {
  return (fs::path(dir_) / session_ / "lb3" / ("Cam" + std::to_string(camera + 1)) /
          (std::to_string(utime) + ".tiff"))
      .string();
}

std::string NcltWriter::ScanPath(std::int64_t utime) const {
  return (fs::path(dir_) / session_ / "velodyne_sync" / (std::to_string(utime) + ".bin")).string();
}

std::string NcltWriter::GroundTruthPath() const {
  return (fs::path(dir_) / session_ / ("groundtruth_" + session_ + ".csv")).string();
}

std::string NcltWriter::CamParamsDir() const { return (fs::path(dir_) / "cam_params").string(); }

void NcltWriter::WriteCamParams(int camera) const {
  const RigCamera& cam = rig_.cameras[camera];
  const std::string k = std::to_string(camera + 1);
  const fs::path params(CamParamsDir());
  const PinholeCamera raw = RawCamera(cam.intrinsics);

  const char* row = "%.10f, %.10f, %.10f\n";
  WriteTextFile((params / ("K_cam" + k + ".csv")).string(),
                Format(row, raw.fx, 0.0, raw.cx) + Format(row, 0.0, raw.fy, raw.cy) + Format(row, 0.0, 0.0, 1.0));

  const Vector6d x = IsometryToXyzRpyDegrees(T_lb3_raw(cam));
  WriteTextFile((params / ("x_lb3_c" + k + ".csv")).string(),
                Format("%.10f, %.10f, %.10f, ", x[0], x[1], x[2]) + Format("%.10f, %.10f, %.10f\n", x[3], x[4], x[5]));

  // Identity undistortion map of the raw image, streamed (W*H lines).
  const std::string u2d = (params / ("U2D_Cam" + k + "_" + std::to_string(raw.width) + "X" +
                                     std::to_string(raw.height) + ".txt"))
                              .string();
  std::FILE* file = std::fopen(u2d.c_str(), "wb");
  if (file == nullptr) throw FileError(u2d, "cannot open for writing");
  bool ok = std::fprintf(file, "width/cols = %d , height/rows = %d\n", raw.width, raw.height) > 0;
  for (int v = 0; ok && v < raw.height; ++v)
    for (int u = 0; ok && u < raw.width; ++u) ok = std::fprintf(file, "%d %d %d %d\n", v, u, v, u) > 0;
  ok = (std::fclose(file) == 0) && ok;
  if (!ok) throw FileError(u2d, "write failed");
}

void NcltWriter::WriteScan(const LidarScan& scan, const std::string& path) const {
  std::vector<char> bytes;
  bytes.reserve(8 * scan.size());
  for (const pcl::PointXYZI& point : scan.points) {
    const Eigen::Vector3d p = rig_.T_body_lidar * Eigen::Vector3d(point.x, point.y, point.z);
    const auto x = EncodeCoordinate(p.x()), y = EncodeCoordinate(p.y()), z = EncodeCoordinate(p.z());
    if (!x || !y || !z) continue;
    const float intensity = std::isfinite(point.intensity) ? std::clamp(point.intensity, 0.0f, 1.0f) : 0.0f;
    char record[8];
    PutUint16(*x, record);
    PutUint16(*y, record + 2);
    PutUint16(*z, record + 4);
    record[6] = static_cast<char>(static_cast<std::uint8_t>(std::lround(255.0f * intensity)));
    record[7] = 0;  // laser_id: unknown
    bytes.insert(bytes.end(), record, record + 8);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path, "cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw FileError(path, "write failed");
}

void NcltWriter::WriteFrame(const Frame& frame, const Eigen::Isometry3d& T_w_body) {
  const std::string gt = GroundTruthPath();
  const std::int64_t utime = Utime(frame.timestamp);
  if (last_utime_ && utime <= *last_utime_)
    throw FileError(gt, "frame " + std::to_string(frame.index) + ": utime " + std::to_string(utime) +
                            " does not increase (previous " + std::to_string(*last_utime_) + ")");
  if (static_cast<int>(frame.images.size()) != rig_.num_cameras())
    throw FileError(dir_, "frame " + std::to_string(frame.index) + " has " + std::to_string(frame.images.size()) +
                              " images for " + std::to_string(rig_.num_cameras()) + " cameras");

  for (int c = 0; c < rig_.num_cameras(); ++c) {
    const ImageF& image = frame.images[c];
    if (image.empty()) continue;
    const std::string path = ImagePath(c, utime);
    const PinholeCamera& cam = rig_.cameras[c].intrinsics;
    if (image.cols != cam.width || image.rows != cam.height)
      throw FileError(path, "image of " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                " for a camera of " + std::to_string(cam.width) + "x" + std::to_string(cam.height));
    cv::Mat raw;
    cv::rotate(ToGray8(image), raw, cv::ROTATE_90_COUNTERCLOCKWISE);
    bool ok = false;
    try {
      ok = cv::imwrite(path, raw);
    } catch (const cv::Exception& e) {
      throw FileError(path, std::string("cannot write TIFF: ") + e.what());
    }
    if (!ok) throw FileError(path, "cannot write TIFF");
  }

  WriteScan(frame.scan, ScanPath(utime));

  const Vector6d x = IsometryToXyzRpy(T_w_body);
  char line[256];
  std::snprintf(line, sizeof line, "%lld,%.10f,%.10f,%.10f,%.10f,%.10f,%.10f\n", static_cast<long long>(utime), x[0],
                x[1], x[2], x[3], x[4], x[5]);
  ground_truth_ << line << std::flush;
  if (!ground_truth_) throw FileError(gt, "write failed");
  last_utime_ = utime;
}

}  // namespace pdlvo::synthetic
