#include "synthetic/path_index.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdlvo::synthetic {

PathIndex::PathIndex(std::vector<PathSample> path, double radius_m) : path_(std::move(path)), radius_(radius_m) {
  CHECK(!path_.empty());
  Eigen::Vector2d lo = path_[0].position, hi = lo;
  for (const PathSample& s : path_) {
    lo = lo.cwiseMin(s.position);
    hi = hi.cwiseMax(s.position);
  }
  origin_ = lo.array() - radius_m - cell_;
  nx_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * radius_m) / cell_)) + 3;
  ny_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * radius_m) / cell_)) + 3;
  nearest_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
  std::vector<double> best(nearest_.size(), std::numeric_limits<double>::infinity());
  const int reach = static_cast<int>(std::ceil(radius_m / cell_)) + 1;
  for (int i = 0; i < static_cast<int>(path_.size()); ++i) {
    const Eigen::Vector2d p = path_[i].position;
    const int cx = static_cast<int>((p.x() - origin_.x()) / cell_), cy = static_cast<int>((p.y() - origin_.y()) / cell_);
    for (int y = std::max(0, cy - reach); y < std::min(ny_, cy + reach + 1); ++y) {
      for (int x = std::max(0, cx - reach); x < std::min(nx_, cx + reach + 1); ++x) {
        const Eigen::Vector2d centre = origin_ + cell_ * Eigen::Vector2d(x + 0.5, y + 0.5);
        const double d = (centre - p).squaredNorm();
        const std::size_t k = static_cast<std::size_t>(y) * nx_ + x;
        if (d < best[k] && d <= (radius_m + cell_) * (radius_m + cell_)) {
          best[k] = d;
          nearest_[k] = i;
        }
      }
    }
  }
}

int PathIndex::NearestSample(const Eigen::Vector2d& xy) const {
  const double fx = (xy.x() - origin_.x()) / cell_, fy = (xy.y() - origin_.y()) / cell_;
  if (fx < 0 || fy < 0 || fx >= nx_ || fy >= ny_) return -1;
  return nearest_[static_cast<std::size_t>(fy) * nx_ + static_cast<std::size_t>(fx)];
}

bool PathIndex::Locate(const Eigen::Vector2d& xy, double* along, double* lateral) const {
  const int i = NearestSample(xy);
  if (i < 0) return false;
  // The nearest point on the segments around the nearest sample (a cell's
  // sample may be a few samples off the true nearest one, so look around).
  double best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(path_.size());
  for (int j = std::max(0, i - 4); j < std::min(n - 1, i + 4); ++j) {
    const Eigen::Vector2d a = path_[j].position, b = path_[j + 1].position;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 1e-12 ? std::clamp((xy - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * ab;
    const double d = (xy - q).norm();
    if (d < best) {
      best = d;
      *along = path_[j].distance + t * (path_[j + 1].distance - path_[j].distance);
      const Eigen::Vector2d dir = len2 > 1e-12 ? Eigen::Vector2d(ab / std::sqrt(len2))
                                               : Eigen::Vector2d(std::cos(path_[j].heading), std::sin(path_[j].heading));
      const Eigen::Vector2d r = xy - q;
      *lateral = dir.x() * r.y() - dir.y() * r.x() >= 0.0 ? d : -d;
    }
  }
  if (n == 1) {
    *along = 0.0;
    *lateral = (xy - path_[0].position).norm();
    best = *lateral;
  }
  return best <= radius_;
}

double PathIndex::Distance(const Eigen::Vector2d& xy) const {
  double along, lateral;
  if (!Locate(xy, &along, &lateral)) return std::numeric_limits<double>::max();
  return std::abs(lateral);
}

}  // namespace pdlvo::synthetic
