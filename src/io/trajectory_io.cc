#include "io/trajectory_io.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/errors.h"

namespace pdlvo {
namespace {

// The numbers of one data line and where it was.
struct NumberRow {
  int line = 0;
  std::vector<double> values;
};

std::string LineError(int line, const std::string& problem) {
  return "line " + std::to_string(line) + ": " + problem;
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Parses one whitespace-separated token as a finite double (C locale).
double ParseToken(const std::string& path, int line, int column,
                  const std::string& token) {
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars rejects '+'
  double value = 0.0;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || stop != end) {
    throw FileError(path, LineError(line, "column " + std::to_string(column) +
                                              " is not a number: '" + token + "'"));
  }
  if (!std::isfinite(value)) {
    throw FileError(path, LineError(line, "column " + std::to_string(column) +
                                              " is not finite: '" + token + "'"));
  }
  return value;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw FileError(path, std::string("cannot open file (") +
                              std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  return text.str();
}

// Reads every data line of a text as exactly `columns` numbers.
std::vector<NumberRow> ReadNumberRows(const std::string& all_text, const std::string& path,
                                      size_t columns, const std::string& layout) {
  std::istringstream in(all_text);
  std::vector<NumberRow> rows;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    std::istringstream fields(text);
    std::vector<std::string> tokens;
    for (std::string token; fields >> token;) tokens.push_back(token);
    if (tokens.empty() || tokens.front()[0] == '#') continue;
    if (tokens.size() != columns) {
      throw FileError(path, LineError(line, "expected " + std::to_string(columns) +
                                                " numbers (" + layout + "), found " +
                                                std::to_string(tokens.size())));
    }
    NumberRow row;
    row.line = line;
    for (size_t c = 0; c < columns; ++c) {
      row.values.push_back(ParseToken(path, line, static_cast<int>(c + 1), tokens[c]));
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw FileError(path, "no poses found");
  return rows;
}

using internal::FilePtr;

FilePtr OpenForWriting(const std::string& path) {
  FilePtr file(std::fopen(path.c_str(), "w"));
  if (!file) {
    throw FileError(path, std::string("cannot open for writing (") +
                              std::strerror(errno) + ")");
  }
  return file;
}

void CheckWritten(const std::string& path, std::FILE* file, int printed) {
  if (printed < 0 || std::fflush(file) != 0) {
    throw FileError(path, std::string("write failed (") + std::strerror(errno) + ")");
  }
}

constexpr char kTumHeader[] = "# timestamp tx ty tz qx qy qz qw\n";

void WriteTumLine(const std::string& path, std::FILE* file, const StampedPose& pose) {
  Eigen::Quaterniond q(pose.T_w_b.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;  // q and -q are the same rotation
  const Eigen::Vector3d& p = pose.T_w_b.translation();
  const int printed =
      std::fprintf(file, "%.9f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", pose.t,
                   p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  CheckWritten(path, file, printed);
}

}  // namespace

Trajectory ReadTumTrajectory(const std::string& path) {
  return ParseTumTrajectory(ReadTextFile(path), path);
}

Trajectory ReadKittiTrajectory(const std::string& path) {
  return ParseKittiTrajectory(ReadTextFile(path), path);
}

Trajectory ParseTumTrajectory(const std::string& text, const std::string& path) {
  Trajectory trajectory;
  for (const NumberRow& row : ReadNumberRows(text, path, 8, "t tx ty tz qx qy qz qw")) {
    const std::vector<double>& v = row.values;
    if (!trajectory.empty() && v[0] < trajectory.back().t) {
      throw FileError(path, LineError(row.line, "timestamp " + FormatNumber(v[0]) +
                                                    " is smaller than the one before, " +
                                                    FormatNumber(trajectory.back().t)));
    }
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // (w, x, y, z)
    const double norm = q.norm();
    if (std::abs(norm - 1.0) > kUnitTolerance) {
      throw FileError(path, LineError(row.line, "quaternion norm " + FormatNumber(norm) +
                                                    " is not 1 (tolerance 1e-3)"));
    }
    StampedPose pose;
    pose.t = v[0];
    pose.T_w_b.linear() = q.normalized().toRotationMatrix();
    pose.T_w_b.translation() << v[1], v[2], v[3];
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory ParseKittiTrajectory(const std::string& text, const std::string& path) {
  Trajectory trajectory;
  for (const NumberRow& row : ReadNumberRows(text, path, 12, "row-major 3x4 [R|t]")) {
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> m(row.values.data());
    const Eigen::Matrix3d R = m.leftCols<3>();
    const double orthogonality =
        (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality > kUnitTolerance || R.determinant() <= 0.0) {
      throw FileError(path, LineError(row.line, "the 3x3 block is not a rotation "
                                                "(max|R^T R - I| = " +
                                                    FormatNumber(orthogonality) +
                                                    ", det = " +
                                                    FormatNumber(R.determinant()) + ")"));
    }
    StampedPose pose;
    pose.t = static_cast<double>(trajectory.size());
    pose.T_w_b.linear() = R;
    pose.T_w_b.translation() = m.col(3);
    trajectory.push_back(pose);
  }
  return trajectory;
}

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  FilePtr file = OpenForWriting(path);
  CheckWritten(path, file.get(), std::fputs(kTumHeader, file.get()));
  for (const StampedPose& pose : trajectory) WriteTumLine(path, file.get(), pose);
}

void WriteKittiTrajectory(const std::string& path, const Trajectory& trajectory) {
  FilePtr file = OpenForWriting(path);
  for (const StampedPose& pose : trajectory) {
    const Eigen::Matrix4d& m = pose.T_w_b.matrix();
    int printed = 0;
    for (int r = 0; r < 3 && printed >= 0; ++r) {
      for (int c = 0; c < 4 && printed >= 0; ++c) {
        printed = std::fprintf(file.get(), r == 2 && c == 3 ? "%.17g\n" : "%.17g ",
                               m(r, c));
      }
    }
    CheckWritten(path, file.get(), printed);
  }
}

TumTrajectoryWriter::TumTrajectoryWriter(const std::string& path)
    : path_(path), file_(OpenForWriting(path)) {
  CheckWritten(path_, file_.get(), std::fputs(kTumHeader, file_.get()));
}

void TumTrajectoryWriter::Append(const StampedPose& pose) {
  WriteTumLine(path_, file_.get(), pose);
}

}  // namespace pdlvo
