#pragma once
// Trajectory files in the two formats the field uses.
//
// TUM: one pose a line, "t tx ty tz qx qy qz qw" (seconds, metres, Hamilton
// quaternion with w last). Lines whose first non-blank character is '#' and
// blank lines are skipped. Tokens are separated by spaces or tabs.
// KITTI: one pose a line, the 12 numbers of the row-major 3x4 matrix [R|t].
// The file has no timestamps: reading sets t to the pose's index (0, 1, ...).
//
// Readers throw InputError naming the file, the line and the problem on: a
// missing file, a file without poses, a wrong number of columns, a token that
// is not a number, NaN or inf, a rotation that is not one (below), and, for
// TUM, a timestamp smaller than the one before it.
//
// Rotations: a TUM quaternion whose norm is within kUnitTolerance of 1 is
// normalised (files print 4 to 9 digits); one further from 1 is an error. A
// KITTI rotation block R must satisfy max|R^T R - I| <= kUnitTolerance and
// det(R) > 0; it is kept as written, not re-orthonormalised, as evo does.
//
// Equal consecutive TUM timestamps are accepted: the TUM RGB-D benchmark's
// own fr2/desk ground truth contains one, and evo reads it (its association
// then picks the first of the two).
#include <cstdio>
#include <memory>
#include <string>

#include "geometry/trajectory.h"

namespace pdlvo {

constexpr double kUnitTolerance = 1e-3;

namespace internal {
struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace internal

Trajectory ReadTumTrajectory(const std::string& path);
Trajectory ReadKittiTrajectory(const std::string& path);

// The same from the text of a trajectory file held in memory; `source` names
// it in error messages.
Trajectory ParseTumTrajectory(const std::string& text, const std::string& path);
Trajectory ParseKittiTrajectory(const std::string& text, const std::string& path);

// Whole-file writers; they throw InputError if the file cannot be written.
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);
void WriteKittiTrajectory(const std::string& path, const Trajectory& trajectory);

// One TUM line per Append(), flushed at once, so that a crash loses nothing
// already written. The file starts with a '#' header line. Time is printed
// with %.9f, the other numbers with %.17g (they read back bit for bit).
class TumTrajectoryWriter {
 public:
  explicit TumTrajectoryWriter(const std::string& path);
  void Append(const StampedPose& pose);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  internal::FilePtr file_;
};

}  // namespace pdlvo
