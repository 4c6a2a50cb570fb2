#pragma once
// Bilinear sampling of a float image at sub-pixel positions, with the exact
// derivative of the interpolant.
//
// The interpolant is piecewise bilinear on the cells between pixel centres; at
// a cell boundary the cell whose top-left corner is floor(u), floor(v) is used
// (clamped so that the last row and column are reachable). The same Evaluate()
// serves doubles and ceres::Jet, so analytic and automatic derivatives see one
// and the same function and agree to rounding.
#include <ceres/jet.h>
#include <glog/logging.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "image/image.h"

namespace pdlvo {

class ImageSampler {
 public:
  ImageSampler() = default;
  // Keeps a view of `image`, which must outlive the sampler.
  explicit ImageSampler(const ImageF& image)
      : data_(image.ptr<float>(0)), stride_(static_cast<int>(image.step1())), width_(image.cols),
        height_(image.rows) {
    CHECK(image.cols >= 2 && image.rows >= 2) << "image too small to interpolate";
  }

  int width() const { return width_; }
  int height() const { return height_; }

  // True where Evaluate may be called: [0, width - 1] x [0, height - 1].
  bool InBounds(double u, double v) const {
    return u >= 0.0 && v >= 0.0 && u <= width_ - 1 && v <= height_ - 1;
  }

  // Value and derivatives d/du, d/dv of the interpolant; requires InBounds(u, v).
  void Evaluate(double u, double v, double* value, double* du, double* dv) const {
    DCHECK(InBounds(u, v)) << u << " " << v;
    // u, v >= 0 here, so truncation is floor (and much cheaper than std::floor
    // without SSE4.1).
    const int x0 = std::min(static_cast<int>(u), width_ - 2);
    const int y0 = std::min(static_cast<int>(v), height_ - 2);
    const double fx = u - x0, fy = v - y0;
    const float* p = data_ + y0 * stride_ + x0;
    Interpolate(p, fx, fy, value, du, dv);
  }

  // Value and derivatives at (u + o_m.x, v + o_m.y) for N integer offsets
  // o_m: one cell position and one pair of weights serve every sample. Returns
  // false, writing nothing, unless every sample lies in [0, width - 1) x
  // [0, height - 1) (below the last column and row, where Evaluate clamps);
  // there the results equal Evaluate's up to rounding.
  template <std::size_t N>
  bool EvaluateShifted(double u, double v, const std::array<Eigen::Vector2i, N>& offsets, double* value, double* du,
                       double* dv) const {
    if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return false;
    const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
    // The offsets' bounding box, without a branch per offset.
    int min_x = offsets[0].x(), max_x = min_x, min_y = offsets[0].y(), max_y = min_y;
    for (const Eigen::Vector2i& o : offsets) {
      min_x = std::min(min_x, o.x());
      max_x = std::max(max_x, o.x());
      min_y = std::min(min_y, o.y());
      max_y = std::max(max_y, o.y());
    }
    if (x0 + min_x < 0 || y0 + min_y < 0 || x0 + max_x > width_ - 2 || y0 + max_y > height_ - 2) return false;
    const double fx = u - x0, fy = v - y0;
    const float* centre = data_ + y0 * stride_ + x0;
    for (std::size_t m = 0; m < N; ++m) {
      const float* p = centre + offsets[m].y() * stride_ + offsets[m].x();
      Interpolate(p, fx, fy, &value[m], &du[m], &dv[m]);
    }
    return true;
  }

  // Value and derivatives at (u + o_m.x, v + o_m.y) for N real offsets (a
  // warped pattern). Returns false, writing nothing, unless every sample lies
  // in [0, width - 1) x [0, height - 1), where Evaluate does not clamp; there
  // each result is Evaluate's, bit for bit.
  template <int N>
  bool EvaluateOffsets(double u, double v, const Eigen::Matrix<double, 2, N>& offsets, double* value, double* du,
                       double* dv) const {
    double pu[N], pv[N];
    for (int m = 0; m < N; ++m) {
      pu[m] = u + offsets(0, m);
      pv[m] = v + offsets(1, m);
      if (!(pu[m] >= 0.0 && pv[m] >= 0.0 && pu[m] < width_ - 1 && pv[m] < height_ - 1)) return false;
    }
    for (int m = 0; m < N; ++m) {
      const int x0 = static_cast<int>(pu[m]), y0 = static_cast<int>(pv[m]);
      const double fx = pu[m] - x0, fy = pv[m] - y0;
      const float* p = data_ + y0 * stride_ + x0;
      Interpolate(p, fx, fy, &value[m], &du[m], &dv[m]);
    }
    return true;
  }

  double operator()(double u, double v) const {
    double value, du, dv;
    Evaluate(u, v, &value, &du, &dv);
    return value;
  }

  template <int N>
  ceres::Jet<double, N> operator()(const ceres::Jet<double, N>& u, const ceres::Jet<double, N>& v) const {
    double value, du, dv;
    Evaluate(u.a, v.a, &value, &du, &dv);
    return ceres::Jet<double, N>(value, du * u.v + dv * v.v);
  }

  // Asks the cache for the pixels within `radius` (+1 for the interpolation)
  // of (u, v), wherever that is, so that sampling there soon does not wait
  // for memory. Changes nothing.
  void Prefetch(double u, double v, int radius) const {
    if (!(u >= 0.0 && v >= 0.0 && u < width_ && v < height_)) return;
    const int x0 = std::max(static_cast<int>(u) - radius, 0);
    const int x1 = std::min(static_cast<int>(u) + radius + 1, width_ - 1);
    const int y0 = std::max(static_cast<int>(v) - radius, 0);
    const int y1 = std::min(static_cast<int>(v) + radius + 1, height_ - 1);
    for (int y = y0; y <= y1; ++y) {
      const float* row = data_ + y * stride_;
      __builtin_prefetch(row + x0);
      __builtin_prefetch(row + x1);
    }
  }

 private:
  // The interpolant and its derivatives in the cell whose top-left pixel is
  // p, at the fractions (fx, fy) of the cell.
  void Interpolate(const float* p, double fx, double fy, double* value, double* du, double* dv) const {
    const double i00 = p[0], i10 = p[1], i01 = p[stride_], i11 = p[stride_ + 1];
    const double top = i00 + fx * (i10 - i00);
    const double bottom = i01 + fx * (i11 - i01);
    *value = top + fy * (bottom - top);
    *du = (i10 - i00) + fy * ((i11 - i01) - (i10 - i00));
    *dv = bottom - top;
  }

  const float* data_ = nullptr;
  int stride_ = 0;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace pdlvo
