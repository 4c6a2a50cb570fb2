#pragma once
// One time step of a recording: an image per rig camera and a LiDAR sweep.
#include <string>
#include <vector>

#include "image/image.h"
#include "lidar/lidar_scan.h"

namespace pdlvo {

struct Frame {
  int index = 0;
  double timestamp = 0.0;  // seconds
  // One image per rig camera, in rig order, float intensities 0..255. An empty
  // image means the camera has no image in this frame.
  std::vector<ImageF> images;
  LidarScan scan;  // in the LiDAR frame
  // What could not be loaded (an image or the scan missing, corrupt or of the
  // wrong size), one "<file>: <problem>" each; that image or scan is empty.
  std::vector<std::string> faults;
};

}  // namespace pdlvo
