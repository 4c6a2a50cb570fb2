#pragma once
// The map of a run: the points every keyframe selected (with their LiDAR
// depth), in the world frame at the keyframes' final poses.
#include <cstddef>
#include <string>
#include <vector>

#include "odometry/odometry.h"

namespace pdlvo {

// Writes a binary PCD with the float fields x y z intensity (the keyframe
// image's intensity, 0..255), keyframe after keyframe in the order given, and
// returns the number of points. Raises InputError if the file cannot be written.
std::size_t WriteKeyframeMap(const std::vector<Keyframe>& keyframes, const std::string& path);

}  // namespace pdlvo
