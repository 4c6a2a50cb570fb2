#include "io/nclt_calibration.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <regex>
#include <sstream>
#include <vector>

#include "common/errors.h"
#include "common/parse_number.h"
#include "geometry/xyz_rpy_pose.h"
#include "image/image_pyramid.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

std::string ReadWholeFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, fs::exists(path) ? "cannot open " + what : what + " does not exist");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The numbers of a small CSV file (commas and/or blanks between numbers), row by row.
std::vector<std::vector<double>> ReadNumberRows(const std::string& path, const std::string& what) {
  std::istringstream in(ReadWholeFile(path, what));
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream items(line);
    std::vector<double> row;
    for (std::string token; items >> token;) {
      const std::optional<double> value = ParseFiniteNumber(token);
      if (!value) throw FileError(path, "line " + std::to_string(number) + ": '" + token + "' is not a finite number");
      row.push_back(*value);
    }
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

// Parses the next number of the line starting at `p`; false at the end of the line.
bool NextNumber(const char*& p, const char* end, double* value) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  if (p == end || *p == '\n') return false;
  const auto result = std::from_chars(p, end, *value);
  if (result.ec != std::errc()) return false;
  p = result.ptr;
  return true;
}

cv::Mat RotateUpright(const cv::Mat& image) {
  cv::Mat upright;
  cv::rotate(image, upright, cv::ROTATE_90_CLOCKWISE);
  return upright;
}

}  // namespace

NcltUndistortionMap ReadNcltUndistortionMap(const std::string& path) {
  const std::string text = ReadWholeFile(path, "undistortion map");
  const std::size_t header_end = std::min(text.find('\n'), text.size());
  static const std::regex kHeader(R"(^\s*width/cols\s*=\s*(\d+)\s*,\s*height/rows\s*=\s*(\d+)\s*$)");
  std::smatch m;
  const std::string header = text.substr(0, header_end);
  if (!std::regex_match(header, m, kHeader))
    throw FileError(path, "line 1: expected 'width/cols = W , height/rows = H', got '" + header + "'");
  const int width = std::stoi(m[1].str()), height = std::stoi(m[2].str());
  if (width < 1 || height < 1 || width > 100000 || height > 100000)
    throw FileError(path, "line 1: impossible image size");

  NcltUndistortionMap map;
  map.map_u.create(height, width);
  map.map_v.create(height, width);
  cv::Mat1b seen(height, width, static_cast<uchar>(0));
  const char* p = text.data() + std::min(header_end + 1, text.size());
  const char* const end = text.data() + text.size();
  long long count = 0;
  for (long long line = 2; p < end; ++line) {
    const char* const line_start = p;
    double values[4];
    int n = 0;
    while (n < 4 && NextNumber(p, end, &values[n])) ++n;
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    const bool at_line_end = p == end || *p == '\n';
    if (n == 0 && at_line_end) {  // blank line
      p += p < end;
      continue;
    }
    const std::string where = "line " + std::to_string(line) + ": ";
    if (n != 4 || !at_line_end)
      throw FileError(path, where + "expected 'v u v_src u_src', got '" +
                                std::string(line_start, std::find(line_start, end, '\n')) + "'");
    const double v = values[0], u = values[1];
    if (v != std::floor(v) || u != std::floor(u) || v < 0 || u < 0 || v >= height || u >= width)
      throw FileError(path, where + "pixel (v, u) outside the " + std::to_string(width) + "x" + std::to_string(height) +
                                " image or not whole");
    if (!std::isfinite(values[2]) || !std::isfinite(values[3])) throw FileError(path, where + "non-finite source");
    uchar& flag = seen(static_cast<int>(v), static_cast<int>(u));
    if (flag) throw FileError(path, where + "pixel given twice");
    flag = 1;
    map.map_v(static_cast<int>(v), static_cast<int>(u)) = static_cast<float>(values[2]);
    map.map_u(static_cast<int>(v), static_cast<int>(u)) = static_cast<float>(values[3]);
    ++count;
    p += p < end;
  }
  if (count != static_cast<long long>(width) * height)
    throw FileError(path, "has " + std::to_string(count) + " pixels, the header says " + std::to_string(width) + "x" +
                              std::to_string(height));
  return map;
}

std::string FindNcltUndistortionMap(const std::string& calib_dir, int k) {
  const std::string prefix = "U2D_Cam" + std::to_string(k) + "_";
  std::vector<std::string> found;
  if (fs::is_directory(calib_dir))
    for (const auto& entry : fs::directory_iterator(calib_dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(prefix, 0) == 0 && entry.path().extension() == ".txt") found.push_back(entry.path().string());
    }
  if (found.empty())
    throw FileError(calib_dir, "no " + prefix + "<W>X<H>.txt (the undistortion map of Cam" + std::to_string(k) + ")");
  if (found.size() > 1) throw FileError(calib_dir, "more than one " + prefix + "*.txt");
  return found.front();
}

PinholeCamera ReadNcltIntrinsics(const std::string& path, int width, int height) {
  const std::vector<std::vector<double>> rows = ReadNumberRows(path, "intrinsics file");
  if (rows.size() != 3 || rows[0].size() != 3 || rows[1].size() != 3 || rows[2].size() != 3)
    throw FileError(path, "expected 3 rows of 3 numbers (a 3x3 camera matrix)");
  if (rows[0][1] != 0.0 || rows[1][0] != 0.0 || rows[2][0] != 0.0 || rows[2][1] != 0.0 || rows[2][2] != 1.0 ||
      rows[0][0] <= 0.0 || rows[1][1] <= 0.0)
    throw FileError(path, "not a camera matrix [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = rows[0][0];
  camera.cx = rows[0][2];
  camera.fy = rows[1][1];
  camera.cy = rows[1][2];
  return camera;
}

Eigen::Isometry3d ReadNcltCameraPose(const std::string& path) {
  const std::vector<std::vector<double>> rows = ReadNumberRows(path, "camera pose file");
  if (rows.size() != 1 || rows[0].size() != 6)
    throw FileError(path, "expected one line 'x, y, z, roll, pitch, yaw' (metres, degrees)");
  Vector6d x;
  for (int i = 0; i < 6; ++i) x[i] = rows[0][i];
  return XyzRpyDegreesToIsometry(x);
}

Eigen::Isometry3d NcltBodyFromLadybug() {
  Vector6d x_body_lb3;
  x_body_lb3 << 0.035, 0.002, -1.23, -179.93, -0.23, 0.50;
  return XyzRpyDegreesToIsometry(x_body_lb3);
}

Eigen::Matrix3d NcltUprightFromRaw() { return (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 1).finished(); }

PinholeCamera NcltOutputCamera(const PinholeCamera& undistorted, int downscale, bool upright) {
  const PinholeCamera raw = downscale == 2 ? undistorted.AtLevel(1) : undistorted;
  if (!upright) return raw;
  PinholeCamera up;
  up.width = raw.height;
  up.height = raw.width;
  up.fx = raw.fy;
  up.fy = raw.fx;
  up.cx = raw.height - 1 - raw.cy;
  up.cy = raw.cx;
  return up;
}

Eigen::Isometry3d NcltOutputExtrinsic(const Eigen::Isometry3d& T_body_cam_raw, bool upright) {
  if (!upright) return T_body_cam_raw;
  return T_body_cam_raw * MakeIsometry(Eigen::Matrix3d(NcltUprightFromRaw().transpose()), Eigen::Vector3d::Zero());
}

ImageF NcltOutputImage(const ImageF& raw, const NcltUndistortionMap& map, int downscale, bool upright) {
  ImageF undistorted;
  cv::remap(raw, undistorted, map.map_u, map.map_v, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  if (downscale == 2) undistorted = Downsample2x2(undistorted);
  return upright ? ImageF(RotateUpright(undistorted)) : undistorted;
}

cv::Mat1b NcltOutputMask(const NcltUndistortionMap& map, int downscale, bool upright) {
  const float max_u = static_cast<float>(map.map_u.cols - 1), max_v = static_cast<float>(map.map_u.rows - 1);
  cv::Mat1b mask(map.map_u.size());
  bool all_valid = true;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const float su = map.map_u(v, u), sv = map.map_v(v, u);
      const bool valid = su >= 0.0f && sv >= 0.0f && su <= max_u && sv <= max_v;
      mask(v, u) = valid ? 255 : 0;
      all_valid = all_valid && valid;
    }
  if (all_valid) return cv::Mat1b();
  if (downscale == 2) mask = DownsampleMask2x2(mask);
  return upright ? cv::Mat1b(RotateUpright(mask)) : mask;
}

}  // namespace pdlvo
