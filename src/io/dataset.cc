#include "io/dataset.h"

#include <string>

#include "common/errors.h"

namespace pdlvo {

void CheckFramePosition(const std::string& dir, int i, int num_frames) {
  if (i < 0 || i >= num_frames)
    throw InputError(dir + ": frame " + std::to_string(i) + " out of range (" + std::to_string(num_frames) +
                     " frames)");
}

Frame Dataset::ReadFrame(int i) const {
  Frame frame = ReadFrameTolerant(i);
  if (!frame.faults.empty()) throw InputError(frame.faults.front());
  return frame;
}

void CheckImageSize(const ImageF& image, const RigCamera& camera, const std::string& path) {
  if (image.cols != camera.intrinsics.width || image.rows != camera.intrinsics.height)
    throw FileError(path, "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                              " but rig camera '" + camera.name + "' is " + std::to_string(camera.intrinsics.width) +
                              "x" + std::to_string(camera.intrinsics.height));
}

}  // namespace pdlvo
