#pragma once
// Image pyramids by 2x2 averaging (docs/design.md 3): level k pixel (i, j) is the
// mean of level k-1 pixels (2i..2i+1, 2j..2j+1); odd trailing rows/columns are
// dropped. PinholeCamera::AtLevel gives the matching intrinsics.
#include <opencv2/core.hpp>

#include <vector>

#include "image/image.h"

namespace pdlvo {

struct PyramidOptions {
  int max_levels = 5;
  // The coarsest level keeps at least this many pixels on its shorter side.
  int min_side = 24;
};

// Number of levels for an image of this size (at least 1).
int NumPyramidLevels(int width, int height, const PyramidOptions& options);

ImageF Downsample2x2(const ImageF& image);
// A mask pixel stays valid at the next level only if all four children are.
cv::Mat1b DownsampleMask2x2(const cv::Mat1b& mask);

class ImagePyramid {
 public:
  ImagePyramid() = default;
  ImagePyramid(const ImageF& image, int num_levels);

  int num_levels() const { return static_cast<int>(levels_.size()); }
  const ImageF& level(int k) const { return levels_.at(k); }

 private:
  std::vector<ImageF> levels_;
};

// One pyramid per image (an empty image gives an empty pyramid), each with
// the level count NumPyramidLevels picks for its size.
std::vector<ImagePyramid> BuildPyramids(const std::vector<ImageF>& images, const PyramidOptions& options);

std::vector<cv::Mat1b> BuildMaskPyramid(const cv::Mat1b& mask, int num_levels);

}  // namespace pdlvo
