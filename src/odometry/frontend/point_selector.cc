#include "odometry/frontend/point_selector.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/median.h"
#include "image/image_sampler.h"
#include "odometry/frontend/footprint_depth.h"
#include "odometry/frontend/pixel_buckets.h"

namespace pdlvo {
namespace {

// The median gradient magnitude of every block (block_size x block_size)
// that `wanted` marks (elsewhere 0), over the pixels whose gradient reads
// only valid pixels of `mask` (empty: all valid), so that what is masked does
// not move the threshold.
cv::Mat1f BlockMedians(const ImageF& magnitude, const cv::Mat& mask, int block_size, const cv::Mat1b& wanted) {
  const auto usable = [&mask](int y, int x) {
    if (mask.empty()) return true;
    const int y0 = std::max(0, y - 1), y1 = std::min(mask.rows - 1, y + 1);
    const int x0 = std::max(0, x - 1), x1 = std::min(mask.cols - 1, x + 1);
    return mask.at<uint8_t>(y, x) != 0 && mask.at<uint8_t>(y0, x) != 0 && mask.at<uint8_t>(y1, x) != 0 &&
           mask.at<uint8_t>(y, x0) != 0 && mask.at<uint8_t>(y, x1) != 0;
  };
  const int bw = (magnitude.cols + block_size - 1) / block_size, bh = (magnitude.rows + block_size - 1) / block_size;
  cv::Mat1f medians(bh, bw, 0.0f);
  std::vector<float> values, scratch;
  for (int by = 0; by < bh; ++by) {
    for (int bx = 0; bx < bw; ++bx) {
      if (!wanted(by, bx)) continue;
      // Filled by index into a block-sized buffer: a push_back per pixel cost
      // as much as the median itself.
      values.resize(static_cast<std::size_t>(block_size) * block_size);
      std::size_t n = 0;
      const int x_begin = bx * block_size, x_end = std::min(magnitude.cols, (bx + 1) * block_size);
      for (int y = by * block_size; y < std::min(magnitude.rows, (by + 1) * block_size); ++y) {
        const float* row = magnitude.ptr<float>(y);
        if (mask.empty()) {
          for (int x = x_begin; x < x_end; ++x) values[n++] = row[x];
        } else {
          for (int x = x_begin; x < x_end; ++x)
            if (usable(y, x)) values[n++] = row[x];
        }
      }
      values.resize(n);
      medians(by, bx) = values.empty() ? 0.0f : MedianOfNonNegative(values, &scratch);
    }
  }
  return medians;
}

struct ProjectionSpacings {
  double nearest;       // to the nearest other projection
  double line_spacing;  // to the nearest one more above or below than beside: the scan lines' spacing
};

// The median distances (pixels) from a projection to its neighbours, over
// every step-th projection (500 to 999 of them where there are more);
// searched within 12 pixels (12 where none is nearer), which keeps the
// search cheap in dense images.
ProjectionSpacings MedianProjectionSpacings(const std::vector<LidarProjection>& projections, int width, int height) {
  constexpr int kCell = 12;
  constexpr int kSample = 500;
  if (projections.size() < 2) return {kCell, kCell};
  const PixelBuckets buckets(width, height, kCell, static_cast<int>(projections.size()),
                             [&projections](int k) { return projections[k].pixel; });
  const int step = std::max<int>(1, static_cast<int>(projections.size()) / kSample);
  std::vector<double> nearest, line_spacings;
  for (int k = 0; k < static_cast<int>(projections.size()); k += step) {
    const Eigen::Vector2d& p = projections[k].pixel;
    double best = kCell * kCell, best_across = kCell * kCell;
    const int bx = buckets.CellX(p.x()), by = buckets.CellY(p.y());
    for (int y = std::max(0, by - 1); y <= std::min(buckets.grid_height() - 1, by + 1); ++y)
      for (int x = std::max(0, bx - 1); x <= std::min(buckets.grid_width() - 1, bx + 1); ++x)
        for (const int* j = buckets.begin(x, y); j != buckets.end(x, y); ++j) {
          if (*j == k) continue;
          const Eigen::Vector2d d = projections[*j].pixel - p;
          best = std::min(best, d.squaredNorm());
          if (std::abs(d.y()) > std::abs(d.x())) best_across = std::min(best_across, d.squaredNorm());
        }
    nearest.push_back(std::sqrt(best));
    line_spacings.push_back(std::sqrt(best_across));
  }
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return {median(nearest), median(line_spacings)};
}

struct Candidate {
  Eigen::Vector2d pixel;
  double depth, gradient;
  bool agrees_across_lines;  // the depth agrees with the scan lines above and below too
};

// Candidates of one camera that pass the gradient, saturation, mask and depth
// consistency tests (`mask` empty: every pixel valid).
std::vector<Candidate> FindCandidates(const ImageF& image, const cv::Mat& mask,
                                      const std::vector<LidarProjection>& projections,
                                      const SelectionOptions& options) {
  std::vector<Candidate> out;
  if (image.empty() || projections.empty()) return out;
  // Only the blocks a projection falls in need their gradients and median
  // (the sky, the car's own body and wherever the LiDAR does not reach need
  // none): the magnitude is computed there alone, with a pixel more to the
  // right and below for the interpolation at the projections.
  const int b = options.border_px;
  const auto inside = [&](const LidarProjection& p) {
    const double u = p.pixel.x(), v = p.pixel.y();
    return !(u < b || v < b || u > image.cols - 1 - b || v > image.rows - 1 - b);
  };
  const int bs = options.block_size;
  cv::Mat1b wanted((image.rows + bs - 1) / bs, (image.cols + bs - 1) / bs, uint8_t{0});
  for (const LidarProjection& p : projections)
    if (inside(p)) wanted(static_cast<int>(p.pixel.y()) / bs, static_cast<int>(p.pixel.x()) / bs) = 1;
  ImageF magnitude(image.rows, image.cols);
  for (int by = 0; by < wanted.rows; ++by) {
    for (int bx = 0; bx < wanted.cols; ++bx) {
      if (!wanted(by, bx)) continue;
      const int first = bx;  // a run of wanted blocks along the row is one region
      while (bx + 1 < wanted.cols && wanted(by, bx + 1)) ++bx;
      ComputeGradientMagnitude(image, cv::Rect(first * bs, by * bs, (bx - first + 1) * bs + 1, bs + 1), &magnitude);
    }
  }
  const cv::Mat1f medians = BlockMedians(magnitude, mask, bs, wanted);
  const ImageSampler sample_gradient(magnitude);

  // The neighbourhood test's radius grows where the scan is sparse in this
  // image (a narrow lens sees the LiDAR's rings and firings many pixels
  // apart); the preference's wider one reaches the lines above and below.
  const ProjectionSpacings spacings = MedianProjectionSpacings(projections, image.cols, image.rows);
  // Neither reaches beyond the image (a huge setting would only slow the search).
  const double r_max = std::max(image.cols, image.rows);
  const double r = std::min(r_max, std::max(options.neighbour_radius_px, options.neighbour_spacings * spacings.nearest));
  const double r_lines = std::min(r_max, std::max(r, options.line_spacings * spacings.line_spacing));
  const auto pixel_of = [&projections](int k) { return projections[k].pixel; };
  const int count = static_cast<int>(projections.size());
  const PixelBuckets buckets(image.cols, image.rows, std::max(1, static_cast<int>(std::ceil(r))), count, pixel_of);
  // Where the wider radius is the narrow one, every candidate agrees across
  // lines and the wider buckets stay empty.
  const PixelBuckets line_buckets(image.cols, image.rows, std::max(1, static_cast<int>(std::ceil(r_lines))),
                                  r_lines > r ? count : 0, pixel_of);
  // Whether the projections within `radius` of projection k (the buckets'
  // cell at least that size) are enough and agree with it on the depth.
  const auto agree = [&](const PixelBuckets& grid, double radius, int k) {
    const LidarProjection& p = projections[k];
    double lo = p.depth, hi = p.depth;
    int neighbours = 0;
    const int bx = grid.CellX(p.pixel.x()), by = grid.CellY(p.pixel.y());
    for (int y = std::max(0, by - 1); y <= std::min(grid.grid_height() - 1, by + 1); ++y) {
      for (int x = std::max(0, bx - 1); x <= std::min(grid.grid_width() - 1, bx + 1); ++x) {
        for (const int* jp = grid.begin(x, y); jp != grid.end(x, y); ++jp) {
          const int j = *jp;
          if (j == k || (projections[j].pixel - p.pixel).squaredNorm() > radius * radius) continue;
          ++neighbours;
          lo = std::min(lo, projections[j].depth);
          hi = std::max(hi, projections[j].depth);
          if (hi - lo > options.max_relative_spread * lo) return false;
        }
      }
    }
    return neighbours >= options.min_neighbours;
  };
  for (int k = 0; k < count; ++k) {
    const LidarProjection& p = projections[k];
    if (!inside(p)) continue;
    const double u = p.pixel.x(), v = p.pixel.y();
    const double g = sample_gradient(u, v);
    const double threshold = medians(static_cast<int>(v) / options.block_size, static_cast<int>(u) / options.block_size) +
                             options.gradient_offset;
    if (g < threshold) continue;
    // The pattern's neighbourhood must be unsaturated and inside the mask (the
    // edge of a masked region is a strong gradient that moves with the rig).
    bool unusable = false;
    for (int dy = -2; dy <= 2 && !unusable; ++dy)
      for (int dx = -2; dx <= 2 && !unusable; ++dx) {
        const int y = static_cast<int>(v) + dy, x = static_cast<int>(u) + dx;
        unusable = image(y, x) >= options.saturation || (!mask.empty() && mask.at<uint8_t>(y, x) == 0);
      }
    if (unusable || !agree(buckets, r, k)) continue;
    out.push_back({p.pixel, p.depth, g, r_lines <= r || agree(line_buckets, r_lines, k)});
  }
  return out;
}

// Keeps at most `quota` candidates, the strongest of each cell of a grid
// whose cell size is the smallest that leaves no more than `quota` cells.
std::vector<Candidate> Spread(std::vector<Candidate> candidates, int quota, int width, int height) {
  if (quota <= 0) return {};
  if (static_cast<int>(candidates.size()) <= quota) return candidates;
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.gradient != b.gradient) return a.gradient > b.gradient;
    return a.pixel.x() != b.pixel.x() ? a.pixel.x() < b.pixel.x() : a.pixel.y() < b.pixel.y();
  });
  auto pick = [&](int cell) {
    const int gw = width / cell + 1, gh = height / cell + 1;
    std::vector<char> taken(static_cast<std::size_t>(gw) * gh, 0);
    std::vector<Candidate> kept;
    for (const Candidate& c : candidates) {  // strongest first
      char& t = taken[static_cast<int>(c.pixel.y() / cell) * gw + static_cast<int>(c.pixel.x() / cell)];
      if (!t) {
        t = 1;
        kept.push_back(c);
      }
    }
    return kept;
  };
  int lo = 1, hi = std::max(width, height);
  while (lo < hi) {  // smallest cell size with at most `quota` points
    const int mid = (lo + hi) / 2;
    if (static_cast<int>(pick(mid).size()) <= quota) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  std::vector<Candidate> kept = pick(lo);
  if (lo > 1 && static_cast<int>(kept.size()) < quota) {
    // One size smaller overshoots: take it and keep the strongest `quota`.
    kept = pick(lo - 1);
    kept.resize(quota);
  }
  return kept;
}

// At most `quota` candidates: those that agree across scan lines spread over
// the image first, the others spread over it to fill what is left. Where the
// quota takes every candidate they stay in their order.
std::vector<Candidate> AcrossLinesFirst(const std::vector<Candidate>& candidates, int quota, int width, int height) {
  if (static_cast<int>(candidates.size()) <= quota) return candidates;
  std::vector<Candidate> agreeing, others;
  for (const Candidate& k : candidates) (k.agrees_across_lines ? agreeing : others).push_back(k);
  std::vector<Candidate> kept = Spread(std::move(agreeing), quota, width, height);
  const int left = quota - static_cast<int>(kept.size());
  if (left > 0)
    for (const Candidate& k : Spread(std::move(others), left, width, height)) kept.push_back(k);
  return kept;
}

}  // namespace

std::vector<int> ShareBudget(const std::vector<int>& candidates, int total) {
  const int n = static_cast<int>(candidates.size());
  std::vector<int> quota(n, 0);
  std::vector<int> open(n);
  std::iota(open.begin(), open.end(), 0);
  int left = total;
  while (left > 0 && !open.empty()) {
    const int share = std::max(1, left / static_cast<int>(open.size()));
    std::vector<int> still_open;
    int given = 0;
    for (int c : open) {
      const int take = std::min(share, candidates[c] - quota[c]);
      quota[c] += take;
      given += take;
      if (quota[c] < candidates[c]) still_open.push_back(c);
    }
    left -= given;
    open = still_open;
    if (given == 0) break;
  }
  return quota;
}

std::vector<DepthPoint> SelectPoints(const std::vector<ImageF>& images, const Rig& rig,
                                     const std::vector<std::vector<LidarProjection>>& projections,
                                     const SelectionOptions& options, SelectionStats* stats) {
  const int n = rig.num_cameras();
  std::vector<std::vector<Candidate>> candidates(n);
  std::vector<int> counts(n);
  for (int c = 0; c < n; ++c) {
    candidates[c] = FindCandidates(c < static_cast<int>(images.size()) ? images[c] : ImageF(), rig.cameras[c].mask,
                                   projections[c], options);
    counts[c] = static_cast<int>(candidates[c].size());
  }
  const std::vector<int> quota = ShareBudget(counts, options.target_total);
  std::vector<DepthPoint> points;
  if (stats != nullptr) {
    stats->candidates = counts;
    stats->selected.assign(n, 0);
    stats->selected_across_lines.assign(n, 0);
  }
  for (int c = 0; c < n; ++c) {
    const PinholeCamera& K = rig.cameras[c].intrinsics;
    for (const Candidate& k : AcrossLinesFirst(candidates[c], quota[c], K.width, K.height)) {
      points.push_back(DepthPoint{c, k.pixel, k.depth, k.gradient, DepthSource::kLidarPoint});
      if (stats != nullptr) {
        ++stats->selected[c];
        stats->selected_across_lines[c] += k.agrees_across_lines ? 1 : 0;
      }
    }
  }
  std::vector<cv::Size> sizes;
  for (const RigCamera& camera : rig.cameras) sizes.emplace_back(camera.intrinsics.width, camera.intrinsics.height);
  SetFootprintDepths(projections, sizes, options.footprint_from_level, options.footprint_radius, &points);
  return points;
}

}  // namespace pdlvo
