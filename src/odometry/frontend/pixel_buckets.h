#pragma once
// Points of an image grouped by the square grid cell their pixel falls in,
// for neighbourhood searches. A counting sort: two passes over the points and
// one array per grid, instead of a vector per cell (a 1-pixel grid over a
// 616x808 image has half a million cells, nearly all empty).
#include <Eigen/Core>

#include <vector>

namespace pdlvo {

class PixelBuckets {
 public:
  // Points 0..count-1 at pixel_of(k), each inside [0, width) x [0, height).
  // Within a cell the points keep their order.
  template <typename PixelOf>
  PixelBuckets(int width, int height, int cell, int count, PixelOf pixel_of)
      : cell_(cell), grid_width_(width / cell + 1), grid_height_(height / cell + 1),
        start_(static_cast<std::size_t>(grid_width_) * grid_height_ + 1, 0), points_(count) {
    std::vector<int> cell_of(count);
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector2d p = pixel_of(k);
      cell_of[k] = CellY(p.y()) * grid_width_ + CellX(p.x());
      ++start_[cell_of[k] + 1];
    }
    for (std::size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
    std::vector<int> next(start_.begin(), start_.end() - 1);
    for (int k = 0; k < count; ++k) points_[next[cell_of[k]]++] = k;
  }

  int grid_width() const { return grid_width_; }
  int grid_height() const { return grid_height_; }
  int CellX(double u) const { return static_cast<int>(u / cell_); }
  int CellY(double v) const { return static_cast<int>(v / cell_); }

  // The points of cell (x, y), as [begin, end).
  const int* begin(int x, int y) const { return points_.data() + start_[y * grid_width_ + x]; }
  const int* end(int x, int y) const { return points_.data() + start_[y * grid_width_ + x + 1]; }

 private:
  int cell_, grid_width_, grid_height_;
  std::vector<int> start_;   // per cell, the offset of its first point in points_
  std::vector<int> points_;  // point indices, cell after cell
};

}  // namespace pdlvo
