#include "odometry/keyframe_map.h"

#include <cstdio>

#include "common/errors.h"
#include "lidar/lidar_scan_io.h"

namespace pdlvo {

KeyframeMapWriter::KeyframeMapWriter(const std::string& path)
    : path_(path), part_path_(path + ".part"), part_(part_path_, std::ios::binary | std::ios::trunc) {
  if (!part_) throw FileError(part_path_, "cannot open for writing");
}

void KeyframeMapWriter::Add(const Keyframe& keyframe) {
  std::vector<float> data;
  data.reserve(4 * keyframe.points.size());
  for (const KeyframePoint& point : keyframe.points) {
    const Eigen::Vector3f p_w = (keyframe.T_w_b * point.p_b.cast<double>()).cast<float>();
    data.insert(data.end(), {p_w.x(), p_w.y(), p_w.z(), point.intensity});
  }
  part_.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
  if (!part_) throw FileError(part_path_, "write failed");
  points_ += keyframe.points.size();
}

std::size_t KeyframeMapWriter::Finish() {
  part_.close();
  if (!part_) throw FileError(part_path_, "write failed");
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path_, "cannot open for writing");
  out << BinaryPcdHeader(points_, false);
  std::ifstream part(part_path_, std::ios::binary);
  if (points_ > 0) out << part.rdbuf();
  if (!out) throw FileError(path_, "write failed");
  part.close();
  std::remove(part_path_.c_str());
  return points_;
}

std::size_t WriteKeyframeMap(const std::vector<Keyframe>& keyframes, const std::string& path) {
  KeyframeMapWriter writer(path);
  for (const Keyframe& keyframe : keyframes) writer.Add(keyframe);
  return writer.Finish();
}

}  // namespace pdlvo
