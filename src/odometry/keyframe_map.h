#pragma once
// The map of a run: the points every keyframe selected (with their LiDAR
// depth), in the world frame at the keyframes' final poses.
#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "odometry/odometry.h"

namespace pdlvo {

// Writes the map as a binary PCD with the float fields x y z intensity (the
// keyframe image's intensity, 0..255), keyframe by keyframe as they are added,
// so that no keyframe's points need stay in memory: the points go to
// "<path>.part" at once, Finish() writes `path` (the header needs the count)
// and removes the part file. Raises InputError if a file cannot be written.
class KeyframeMapWriter {
 public:
  explicit KeyframeMapWriter(const std::string& path);
  void Add(const Keyframe& keyframe);
  // Returns the number of points written.
  std::size_t Finish();

 private:
  std::string path_, part_path_;
  std::ofstream part_;
  std::size_t points_ = 0;
};

// The same for keyframes at hand, in the order given.
std::size_t WriteKeyframeMap(const std::vector<Keyframe>& keyframes, const std::string& path);

}  // namespace pdlvo
