#pragma once
// Grayscale float images (intensities 0..255) on OpenCV matrices.
#include <opencv2/core.hpp>

#include <string>

namespace pdlvo {

using ImageF = cv::Mat1f;

// Reads an image file as 8-bit grayscale and converts it to float. Colour images
// are converted to gray (a JPEG, .jpg or .jpeg, to the luma it stores);
// 16-bit images are an error. Raises InputError naming
// the file when it is missing or cannot be decoded.
ImageF ReadGrayImage(const std::string& path);

// Float intensities -> 8-bit with rounding and saturation at 0 and 255.
cv::Mat1b ToGray8(const ImageF& image);
ImageF ToFloat(const cv::Mat1b& image);

// Writes an 8-bit image (rounded and saturated) in the lossless format the
// path's extension names (.png, or .pgm: binary, decoded with no
// decompression); raises InputError on failure.
void WriteGrayImage(const ImageF& image, const std::string& path);

// The magnitude of the central-difference gradients (one-sided at the
// border; float, intensity units per pixel), sqrt(gx^2 + gy^2) in double
// rounded to float, written into `region` (clipped to the image) of
// *magnitude, which must have the image's size; the rest of it is left as it
// is, for callers that need the magnitude in parts of the image only.
void ComputeGradientMagnitude(const ImageF& image, const cv::Rect& region, ImageF* magnitude);

}  // namespace pdlvo
