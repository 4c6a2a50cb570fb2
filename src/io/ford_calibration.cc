#include "io/ford_calibration.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/errors.h"
#include "common/parse_number.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

std::ifstream OpenText(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw FileError(path, fs::exists(path) ? "cannot open " + what : what + " does not exist");
  return in;
}

// The numbers of one line (blanks and/or commas between them, '#' starts a
// comment); InputError naming the file and line on anything that is not a
// finite number.
std::vector<double> LineNumbers(std::string line, const std::string& path, int number) {
  const std::size_t comment = line.find('#');
  if (comment != std::string::npos) line.erase(comment);
  for (char& c : line)
    if (c == ',') c = ' ';
  std::istringstream items(line);
  std::vector<double> values;
  for (std::string token; items >> token;) {
    const std::optional<double> value = ParseFiniteNumber(token);
    if (!value) throw FileError(path, "line " + std::to_string(number) + ": '" + token + "' is not a finite number");
    values.push_back(*value);
  }
  return values;
}

bool IsInteger(double value) { return std::floor(value) == value && std::abs(value) < 1e9; }

}  // namespace

Eigen::Isometry3d ReadFordCameraMatrix(const std::string& path) {
  std::ifstream in = OpenText(path, "camera matrix file");
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::vector<double> row = LineNumbers(line, path, number);
    if (row.empty()) continue;
    if (row.size() != 4 || rows.size() == 3)
      throw FileError(path, "expected 3 rows of 4 numbers [R | t] (line " + std::to_string(number) + ")");
    rows.push_back(row);
  }
  if (rows.size() != 3) throw FileError(path, "expected 3 rows of 4 numbers [R | t], got " +
                                                  std::to_string(rows.size()) + " row(s)");
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = rows[r][c];
    t[r] = rows[r][3];
  }
  const double error = (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (error > kFordRotationTolerance || R.determinant() < 0.0)
    throw FileError(path, "the left 3x3 is not a rotation (|R R^T - I| = " + std::to_string(error) +
                              ", det = " + std::to_string(R.determinant()) + ")");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

std::map<int, PinholeCamera> ReadFordIntrinsics(const std::string& path) {
  std::ifstream in = OpenText(path, "intrinsics file");
  std::map<int, PinholeCamera> cameras;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::vector<double> v = LineNumbers(line, path, number);
    if (v.empty()) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (v.size() != 7) throw FileError(path, where + "expected 'k width height fx fy cx cy' (7 numbers)");
    if (!IsInteger(v[0]) || !IsInteger(v[1]) || !IsInteger(v[2]))
      throw FileError(path, where + "camera number, width and height must be integers");
    if (v[1] <= 0 || v[2] <= 0 || v[3] <= 0 || v[4] <= 0)
      throw FileError(path, where + "width, height, fx and fy must be positive");
    const int k = static_cast<int>(v[0]);
    if (cameras.count(k)) throw FileError(path, where + "camera " + std::to_string(k) + " is given twice");
    cameras[k] = PinholeCamera{static_cast<int>(v[1]), static_cast<int>(v[2]), v[3], v[4], v[5], v[6]};
  }
  if (cameras.empty()) throw FileError(path, "no camera (lines 'k width height fx fy cx cy')");
  return cameras;
}

std::map<int, double> ReadFordTimestampLog(const std::string& path, int column) {
  if (column < 2 || column > 4)
    throw InputError(path + ": the time column must be 2, 3 or 4, not " + std::to_string(column));
  std::ifstream in = OpenText(path, "timestamp log");
  std::map<int, double> times;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::vector<double> v;
    try {
      v = LineNumbers(line, path, number);
    } catch (const InputError&) {
      if (number == 1) continue;  // the header line
      throw;
    }
    if (v.empty()) continue;
    const bool record = v.size() == 4 && IsInteger(v[0]);
    if (!record && number == 1) continue;
    const std::string where = "line " + std::to_string(number) + ": ";
    if (!record) throw FileError(path, where + "expected '<frame number> <number> <number> <number>'");
    const int frame = static_cast<int>(v[0]);
    if (times.count(frame)) throw FileError(path, where + "frame " + std::to_string(frame) + " is given twice");
    times[frame] = v[column - 1];
  }
  if (times.empty()) throw FileError(path, "no records '<frame number> <number> <number> <number>'");
  return times;
}

PinholeCamera FordImageCamera(const PinholeCamera& intrinsics, int recorded_width, int recorded_height,
                              bool double_rows, const std::string& image_path) {
  if (recorded_width == intrinsics.width && recorded_height == intrinsics.height) return intrinsics;
  if (recorded_width == intrinsics.width && 2 * recorded_height == intrinsics.height) {
    if (double_rows) return intrinsics;
    PinholeCamera half = intrinsics;
    half.height = recorded_height;
    half.fy = intrinsics.fy / 2.0;
    half.cy = (intrinsics.cy + 0.5) / 2.0 - 0.5;
    return half;
  }
  throw FileError(image_path, "image is " + std::to_string(recorded_width) + "x" + std::to_string(recorded_height) +
                                  " but the intrinsics are for " + std::to_string(intrinsics.width) + "x" +
                                  std::to_string(intrinsics.height) + " (or images of half its rows)");
}

}  // namespace pdlvo
