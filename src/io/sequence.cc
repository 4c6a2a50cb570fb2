#include "io/sequence.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/errors.h"
#include "io/trajectory_io.h"
#include "lidar/lidar_scan_io.h"

namespace fs = std::filesystem;

namespace pdlvo {
namespace {

constexpr char kFramesHeader[] = "index,timestamp";

std::string SixDigits(int index) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%06d", index);
  return buffer;
}

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}


}  // namespace

std::vector<FrameStamp> ReadFramesCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw FileError(path, "cannot open file");
  std::ostringstream text;
  text << file.rdbuf();
  return ParseFramesCsv(text.str(), path);
}

std::vector<FrameStamp> ParseFramesCsv(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || Trim(line) != kFramesHeader)
    throw FileError(path, std::string("line 1: expected the header '") + kFramesHeader + "'");
  std::vector<FrameStamp> stamps;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string row = Trim(line);
    if (row.empty()) continue;
    const std::string where = "line " + std::to_string(line_number) + ": ";
    const auto comma = row.find(',');
    if (comma == std::string::npos || row.find(',', comma + 1) != std::string::npos)
      throw FileError(path, where + "expected 'index,timestamp'");
    FrameStamp stamp;
    std::size_t used_index = 0, used_time = 0;
    const std::string index_text = Trim(row.substr(0, comma)), time_text = Trim(row.substr(comma + 1));
    try {
      stamp.index = std::stoi(index_text, &used_index);
      stamp.timestamp = std::stod(time_text, &used_time);
    } catch (const std::exception&) {
      throw FileError(path, where + "not numbers: '" + row + "'");
    }
    if (used_index != index_text.size() || used_time != time_text.size())
      throw FileError(path, where + "not numbers: '" + row + "'");
    if (stamp.index < 0) throw FileError(path, where + "negative index");
    if (!std::isfinite(stamp.timestamp)) throw FileError(path, where + "timestamp is not finite");
    if (!stamps.empty()) {
      if (stamp.index <= stamps.back().index) throw FileError(path, where + "index does not increase");
      if (stamp.timestamp <= stamps.back().timestamp)
        throw FileError(path, where + "timestamp does not increase");
    }
    stamps.push_back(stamp);
  }
  if (stamps.empty()) throw FileError(path, "no frames");
  return stamps;
}

SequenceReader::SequenceReader(const std::string& dir) : dir_(dir) {
  if (!fs::is_directory(dir)) throw FileError(dir, "sequence folder does not exist");
  rig_ = ReadRigYaml((fs::path(dir) / "rig.yaml").string());
  stamps_ = ReadFramesCsv((fs::path(dir) / "frames.csv").string());
  const std::string gt = (fs::path(dir) / "groundtruth.tum").string();
  if (fs::exists(gt)) ground_truth_ = ReadTumTrajectory(gt);
  // Each camera's images are all of one format: the first frame that has an
  // image tells which (PNG where none is found, so a fault names the PNG).
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    std::string extension;
    for (const FrameStamp& stamp : stamps_) {
      const fs::path stem = fs::path(dir) / ("cam" + std::to_string(c)) / SixDigits(stamp.index);
      for (const char* candidate : {".png", ".jpg", ".pgm"})
        if (extension.empty() && fs::exists(stem.string() + candidate)) extension = candidate;
      if (!extension.empty()) break;
    }
    image_extension_.push_back(extension.empty() ? ".png" : extension);
  }
  for (const RigCamera& camera : rig_.cameras) {
    undistortion_.push_back(camera.distortion
                                ? std::optional<UndistortionMap>(MakeUndistortionMap(camera.intrinsics, *camera.distortion))
                                : std::nullopt);
  }
}

std::string SequenceReader::Description() const {
  return "pdlvo sequence " + dir_ + ": " + std::to_string(num_frames()) + " frames, " +
         std::to_string(rig_.num_cameras()) + " cameras, " +
         (ground_truth_ ? "ground truth groundtruth.tum" : "no ground truth");
}

std::string SequenceReader::ImagePath(int camera, int frame_index) const {
  return (fs::path(dir_) / ("cam" + std::to_string(camera)) / (SixDigits(frame_index) + image_extension_.at(camera))).string();
}

std::string SequenceReader::ScanPath(int frame_index) const {
  return (fs::path(dir_) / "lidar" / (SixDigits(frame_index) + ".pcd")).string();
}

Frame SequenceReader::ReadFrameTolerant(int i) const {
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
          return undistortion_[c] ? Undistort(image, *undistortion_[c]) : image;
        },
        &frame.faults));
  }
  frame.scan = LoadOrRecordFault([&] { return ReadPcdScan(ScanPath(frame.index)); }, &frame.faults);
  return frame;
}

ImageFormat ParseImageFormat(const std::string& name, const std::string& what) {
  if (name == "png") return ImageFormat::kPng;
  if (name == "pgm") return ImageFormat::kPgm;
  throw InputError(what + ": the image format must be png or pgm, not '" + name + "'");
}

SequenceWriter::SequenceWriter(const std::string& dir, const Rig& rig, ImageFormat format)
    : dir_(dir), rig_(rig), image_extension_(format == ImageFormat::kPgm ? ".pgm" : ".png") {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw FileError(dir, "cannot create folder: " + error.message());
  for (int c = 0; c < rig.num_cameras(); ++c) fs::create_directories(fs::path(dir) / ("cam" + std::to_string(c)));
  fs::create_directories(fs::path(dir) / "lidar");
  WriteRigYaml(rig, (fs::path(dir) / "rig.yaml").string());
  const std::string csv = (fs::path(dir) / "frames.csv").string();
  frames_csv_.open(csv, std::ios::trunc);
  if (!frames_csv_) throw FileError(csv, "cannot open for writing");
  frames_csv_ << kFramesHeader << "\n" << std::flush;
}

void SequenceWriter::WriteFrame(const Frame& frame) {
  const std::string csv = (fs::path(dir_) / "frames.csv").string();
  if (last_ && (frame.index <= last_->index || frame.timestamp <= last_->timestamp))
    throw FileError(csv, "frame " + std::to_string(frame.index) + ": index and timestamp must increase");
  if (static_cast<int>(frame.images.size()) != rig_.num_cameras())
    throw FileError(dir_, "frame " + std::to_string(frame.index) + " has " + std::to_string(frame.images.size()) +
                              " images for " + std::to_string(rig_.num_cameras()) + " cameras");
  for (int c = 0; c < rig_.num_cameras(); ++c) {
    const std::string path =
        (fs::path(dir_) / ("cam" + std::to_string(c)) / (SixDigits(frame.index) + image_extension_)).string();
    CheckImageSize(frame.images[c], rig_.cameras[c], path);
    WriteGrayImage(frame.images[c], path);
  }
  WritePcdScan(frame.scan, (fs::path(dir_) / "lidar" / (SixDigits(frame.index) + ".pcd")).string());
  char row[64];
  std::snprintf(row, sizeof row, "%d,%.9f\n", frame.index, frame.timestamp);
  frames_csv_ << row << std::flush;
  if (!frames_csv_) throw FileError(csv, "write failed");
  last_ = FrameStamp{frame.index, frame.timestamp};
}

}  // namespace pdlvo
