#include "camera/undistortion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace pdlvo {
namespace {

cv::Matx33d RawK(const LensDistortion& d) { return {d.fx, 0, d.cx, 0, d.fy, d.cy, 0, 0, 1}; }

cv::Matx33d PinholeK(const PinholeCamera& p) { return {p.fx, 0, p.cx, 0, p.fy, p.cy, 0, 0, 1}; }

cv::Vec4d Coefficients(const LensDistortion& d) {
  return {d.coefficients[0], d.coefficients[1], d.coefficients[2], d.coefficients[3]};
}

}  // namespace

UndistortionMap MakeUndistortionMap(const PinholeCamera& pinhole, const LensDistortion& distortion) {
  UndistortionMap map;
  const cv::Size size(pinhole.width, pinhole.height);
  if (distortion.model == LensDistortion::Model::kEquidistant) {
    cv::fisheye::initUndistortRectifyMap(RawK(distortion), Coefficients(distortion), cv::Matx33d::eye(),
                                         PinholeK(pinhole), size, CV_32FC1, map.map_x, map.map_y);
  } else {
    cv::initUndistortRectifyMap(RawK(distortion), Coefficients(distortion), cv::Matx33d::eye(), PinholeK(pinhole),
                                size, CV_32FC1, map.map_x, map.map_y);
  }
  return map;
}

ImageF Undistort(const ImageF& raw, const UndistortionMap& map) {
  ImageF out;
  cv::remap(raw, out, map.map_x, map.map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

PinholeCamera UndistortedPinhole(int width, int height, const LensDistortion& distortion) {
  const cv::Size size(width, height);
  cv::Matx33d K;
  if (distortion.model == LensDistortion::Model::kEquidistant) {
    cv::Mat new_K;
    cv::fisheye::estimateNewCameraMatrixForUndistortRectify(RawK(distortion), Coefficients(distortion), size,
                                                            cv::Matx33d::eye(), new_K, 0.0);
    K = new_K;
  } else {
    K = cv::getOptimalNewCameraMatrix(RawK(distortion), Coefficients(distortion), size, 0.0);
  }
  PinholeCamera pinhole;
  pinhole.width = width;
  pinhole.height = height;
  pinhole.fx = K(0, 0);
  pinhole.fy = K(1, 1);
  pinhole.cx = K(0, 2);
  pinhole.cy = K(1, 2);
  return pinhole;
}

}  // namespace pdlvo
