#pragma once
// Undistortion of raw camera images into the pinhole camera of the rig
// (RigCamera::intrinsics), with an OpenCV remap table computed once per camera.
#include <opencv2/core.hpp>

#include "camera/rig.h"
#include "image/image.h"

namespace pdlvo {

// For every pixel of the undistorted (pinhole) image, the raw-image position
// to sample (CV_32FC1 each, pinhole width x height). Pixel centres are integer
// coordinates in both images (OpenCV's convention, as docs/design.md 3).
struct UndistortionMap {
  cv::Mat map_x, map_y;
};

UndistortionMap MakeUndistortionMap(const PinholeCamera& pinhole, const LensDistortion& distortion);

// Bilinear resampling of a raw image (the map's size) through the map; pixels
// whose source falls outside the raw image repeat its border.
ImageF Undistort(const ImageF& raw, const UndistortionMap& map);

// A pinhole camera for the undistorted images of a width x height raw image
// whose every pixel has a raw source (no black border): OpenCV's
// getOptimalNewCameraMatrix with alpha 0 (radtan) or
// fisheye::estimateNewCameraMatrixForUndistortRectify with balance 0 (equidistant).
PinholeCamera UndistortedPinhole(int width, int height, const LensDistortion& distortion);

}  // namespace pdlvo
