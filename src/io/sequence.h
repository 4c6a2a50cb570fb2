#pragma once
// Reader and writer of the pdlvo sequence format (docs/design.md 5):
//   <dir>/rig.yaml, <dir>/frames.csv (header "index,timestamp"),
//   <dir>/cam<i>/<index:06d>.png (or .jpg, .pgm), <dir>/lidar/<index:06d>.pcd,
//   optional <dir>/groundtruth.tum and <dir>/meta.yaml.
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "camera/undistortion.h"
#include "io/dataset.h"

namespace pdlvo {

// Reads frames.csv; raises InputError naming the file and line on a wrong
// header, a malformed row, non-increasing indices or timestamps.
std::vector<FrameStamp> ReadFramesCsv(const std::string& path);

// The same from the text of frames.csv held in memory; `path` only names it in
// error messages.
std::vector<FrameStamp> ParseFramesCsv(const std::string& text, const std::string& path);

class SequenceReader final : public Dataset {
 public:
  // Reads rig.yaml, frames.csv and, when present, groundtruth.tum. Raises
  // InputError when the folder or a required file is missing or bad.
  explicit SequenceReader(const std::string& dir);

  const std::string& dir() const override { return dir_; }
  const Rig& rig() const override { return rig_; }
  const std::vector<FrameStamp>& stamps() const override { return stamps_; }
  const std::optional<Trajectory>& ground_truth() const override { return ground_truth_; }
  std::string Description() const override;

  std::string ImagePath(int camera, int frame_index) const;
  std::string ScanPath(int frame_index) const;

  // Loads frame number i (0-based position in frames.csv, not its index);
  // images of cameras with a distortion in rig.yaml are undistorted into the
  // rig's pinhole intrinsics.
  Frame ReadFrameTolerant(int i) const override;

 private:
  std::string dir_;
  Rig rig_;
  std::vector<FrameStamp> stamps_;
  std::optional<Trajectory> ground_truth_;
  std::vector<std::optional<UndistortionMap>> undistortion_;  // per camera, computed once
  std::vector<std::string> image_extension_;                  // per camera: ".png", ".jpg" or ".pgm"
};

// How a writer stores its images, both lossless 8-bit: PNG, compressed (a
// noisy 616x808 image to about 60%), or PGM, raw bytes that read without
// decoding (about 0.3 ms against 4-5 ms for that PNG).
enum class ImageFormat { kPng, kPgm };

// "png" or "pgm"; raises InputError naming `what` otherwise.
ImageFormat ParseImageFormat(const std::string& name, const std::string& what);

class SequenceWriter {
 public:
  // Creates the folder (and parents) and writes rig.yaml and the frames.csv
  // header. Frames are appended, frames.csv flushed row by row.
  SequenceWriter(const std::string& dir, const Rig& rig, ImageFormat format = ImageFormat::kPng);

  // Writes the frame's images (8-bit, in the writer's format) and scan, then its frames.csv row.
  // Indices and timestamps must increase; image sizes must match the rig.
  void WriteFrame(const Frame& frame);

  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  Rig rig_;
  std::string image_extension_;
  std::ofstream frames_csv_;
  std::optional<FrameStamp> last_;
};

}  // namespace pdlvo
