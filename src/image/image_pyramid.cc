#include "image/image_pyramid.h"

#include <glog/logging.h>

#include <algorithm>

namespace pdlvo {

int NumPyramidLevels(int width, int height, const PyramidOptions& options) {
  CHECK_GT(options.max_levels, 0);
  int levels = 1;
  while (levels < options.max_levels && (std::min(width, height) >> levels) >= options.min_side) ++levels;
  return levels;
}

ImageF Downsample2x2(const ImageF& image) {
  const int w = image.cols / 2, h = image.rows / 2;
  ImageF out(h, w);
  for (int y = 0; y < h; ++y) {
    const float* r0 = image.ptr<float>(2 * y);
    const float* r1 = image.ptr<float>(2 * y + 1);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) o[x] = 0.25f * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
  }
  return out;
}

cv::Mat1b DownsampleMask2x2(const cv::Mat1b& mask) {
  const int w = mask.cols / 2, h = mask.rows / 2;
  cv::Mat1b out(h, w);
  for (int y = 0; y < h; ++y) {
    const uint8_t* r0 = mask.ptr<uint8_t>(2 * y);
    const uint8_t* r1 = mask.ptr<uint8_t>(2 * y + 1);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const bool valid = r0[2 * x] && r0[2 * x + 1] && r1[2 * x] && r1[2 * x + 1];
      o[x] = valid ? 255 : 0;
    }
  }
  return out;
}

ImagePyramid::ImagePyramid(const ImageF& image, int num_levels) {
  CHECK_GT(num_levels, 0);
  levels_.push_back(image);
  for (int k = 1; k < num_levels; ++k) levels_.push_back(Downsample2x2(levels_.back()));
}

std::vector<ImagePyramid> BuildPyramids(const std::vector<ImageF>& images, const PyramidOptions& options) {
  std::vector<ImagePyramid> pyramids(images.size());
  for (std::size_t c = 0; c < images.size(); ++c) {
    if (images[c].empty()) continue;
    pyramids[c] = ImagePyramid(images[c], NumPyramidLevels(images[c].cols, images[c].rows, options));
  }
  return pyramids;
}

std::vector<cv::Mat1b> BuildMaskPyramid(const cv::Mat1b& mask, int num_levels) {
  std::vector<cv::Mat1b> levels{mask};
  for (int k = 1; k < num_levels; ++k) levels.push_back(DownsampleMask2x2(levels.back()));
  return levels;
}

}  // namespace pdlvo
