#include "odometry/trajectory_plot.h"

#include <glog/logging.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/errors.h"

namespace pdlvo {
namespace {

const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kGrid(228, 228, 228);
const cv::Scalar kText(40, 40, 40);
const cv::Scalar kGroundTruth(175, 175, 175);
const cv::Scalar kUnpaired(120, 120, 120);
const cv::Scalar kEstimate(180, 90, 20);  // BGR: blue
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.5;
constexpr int kShift = 4;  // sub-pixel bits of the anti-aliased drawing

// Where things go: the plot area, with margins for labels, legend and colour bar.
constexpr int kMarginLeft = 80, kMarginRight = 140, kMarginTop = 76, kMarginBottom = 56;

// The smallest of 1, 2, 5 x 10^k that is at least x > 0.
double NiceStep(double x) {
  const double power = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= x) return m * power;
  }
  return 10.0 * power;
}

// A label on a grid of `step`, as many decimals as the step needs (and no "-0").
std::string FormatNumber(double value, double step) {
  if (std::abs(value) < 0.5 * step) value = 0.0;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// Viridis, dark blue (0) to yellow (255).
cv::Mat3b ColourScale() {
  cv::Mat1b ramp(256, 1);
  for (int i = 0; i < 256; ++i) ramp(i) = static_cast<uchar>(i);
  cv::Mat3b colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_VIRIDIS);
  return colours;
}

cv::Scalar ScaleColour(const cv::Mat3b& scale, double fraction) {
  const int i = std::clamp(static_cast<int>(std::lround(fraction * 255.0)), 0, 255);
  const cv::Vec3b& c = scale(i);
  return cv::Scalar(c[0], c[1], c[2]);
}

// World (x, y) to pixels: y to the right, x up, the same scale on both axes,
// everything inside the plot area.
class TopView {
 public:
  TopView(const std::vector<Eigen::Vector2d>& xy, const cv::Rect& area) : area_(area) {
    Eigen::Vector2d lo = xy.front(), hi = xy.front();
    for (const Eigen::Vector2d& p : xy) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    centre_ = 0.5 * (lo + hi);
    // 5% of room around the trajectory, at least 1 m across (a standing rig).
    const Eigen::Vector2d extent = ((hi - lo) * 1.1).cwiseMax(1.0);
    pixels_per_metre_ = std::min(area.height / extent.x(), area.width / extent.y());
  }

  cv::Point2d ToPixel(const Eigen::Vector2d& xy) const {
    return {area_.x + 0.5 * area_.width + (xy.y() - centre_.y()) * pixels_per_metre_,
            area_.y + 0.5 * area_.height - (xy.x() - centre_.x()) * pixels_per_metre_};
  }
  double x_at_row(double v) const { return centre_.x() - (v - area_.y - 0.5 * area_.height) / pixels_per_metre_; }
  double y_at_column(double u) const { return centre_.y() + (u - area_.x - 0.5 * area_.width) / pixels_per_metre_; }
  double pixels_per_metre() const { return pixels_per_metre_; }

 private:
  cv::Rect area_;
  Eigen::Vector2d centre_;
  double pixels_per_metre_;
};

cv::Point Fixed(const cv::Point2d& p) {
  return {static_cast<int>(std::lround(p.x * (1 << kShift))), static_cast<int>(std::lround(p.y * (1 << kShift)))};
}

void Line(cv::Mat3b& image, const cv::Point2d& a, const cv::Point2d& b, const cv::Scalar& colour, int thickness) {
  cv::line(image, Fixed(a), Fixed(b), colour, thickness, cv::LINE_AA, kShift);
}

void Text(cv::Mat3b& image, const std::string& text, cv::Point origin, const cv::Scalar& colour = kText) {
  cv::putText(image, text, origin, kFont, kFontScale, colour, 1, cv::LINE_AA);
}

int TextWidth(const std::string& text) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, kFontScale, 1, &baseline).width;
}

// Grid lines every nice step, labelled in metres on the left and bottom edges.
void DrawAxes(cv::Mat3b& image, const TopView& view, const cv::Rect& area) {
  const double step = NiceStep(std::max(area.width, area.height) / view.pixels_per_metre() / 8.0);
  const double y_min = view.y_at_column(area.x), y_max = view.y_at_column(area.x + area.width);
  for (double y = std::ceil(y_min / step) * step; y <= y_max; y += step) {
    const double u = view.ToPixel({0.0, y}).x;
    Line(image, {u, double(area.y)}, {u, double(area.y + area.height)}, kGrid, 1);
    const std::string label = FormatNumber(y, step);
    Text(image, label, {static_cast<int>(u) - TextWidth(label) / 2, area.y + area.height + 18});
  }
  const double x_min = view.x_at_row(area.y + area.height), x_max = view.x_at_row(area.y);
  for (double x = std::ceil(x_min / step) * step; x <= x_max; x += step) {
    const double v = view.ToPixel({x, 0.0}).y;
    Line(image, {double(area.x), v}, {double(area.x + area.width), v}, kGrid, 1);
    const std::string label = FormatNumber(x, step);
    Text(image, label, {area.x - 8 - TextWidth(label), static_cast<int>(v) + 5});
  }
  cv::rectangle(image, area, kText, 1);
  const std::string y_label = "y [m] (right)";
  Text(image, y_label, {area.x + area.width / 2 - TextWidth(y_label) / 2, area.y + area.height + 42});
  Text(image, "x [m] (forward)", {8, area.y - 8});
}

// A vertical bar from 0 (bottom) to max_error (top), labelled in cm or m.
void DrawColourBar(cv::Mat3b& image, const cv::Mat3b& scale, double max_error, const cv::Rect& area) {
  const bool centimetres = max_error < 1.0;
  const double unit = centimetres ? 0.01 : 1.0;
  const cv::Rect bar(area.x + area.width + 24, area.y, 20, area.height);
  for (int row = 0; row < bar.height; ++row) {
    const double fraction = 1.0 - row / std::max(1.0, bar.height - 1.0);
    cv::line(image, {bar.x, bar.y + row}, {bar.x + bar.width - 1, bar.y + row}, ScaleColour(scale, fraction));
  }
  cv::rectangle(image, bar, kText, 1);
  const double step = NiceStep(max_error / unit / 5.0);
  for (double e = 0.0; e <= max_error / unit + 1e-12; e += step) {
    const int v = bar.y + bar.height - 1 - static_cast<int>(std::lround(e * unit / max_error * (bar.height - 1)));
    cv::line(image, {bar.x + bar.width, v}, {bar.x + bar.width + 4, v}, kText);
    Text(image, FormatNumber(e, step), {bar.x + bar.width + 8, v + 5});
  }
  Text(image, centimetres ? "error [cm]" : "error [m]", {bar.x - 10, bar.y - 10});
}

}  // namespace

cv::Mat3b DrawTrajectoryTopView(const Trajectory& estimate, const AteEvaluation* ate,
                                const TrajectoryPlotOptions& options) {
  CHECK(options.width >= 400 && options.height >= 300) << "plot too small for its labels";
  cv::Mat3b image(options.height, options.width);
  image.setTo(kBackground);
  const cv::Rect area(kMarginLeft, kMarginTop, options.width - kMarginLeft - kMarginRight,
                      options.height - kMarginTop - kMarginBottom);
  Text(image, "trajectory, top view of the world frame (x forward, y right)", {kMarginLeft, 22});
  if (estimate.empty()) {
    Text(image, "no poses", {area.x + area.width / 2 - 30, area.y + area.height / 2});
    return image;
  }

  // Ground truth in the estimate's frame: the alignment maps estimate onto
  // ground truth (y = s R x + t), so x = R^T (y - t) / s.
  std::vector<Eigen::Vector2d> truth_xy, estimate_xy;
  for (const StampedPose& pose : estimate) estimate_xy.emplace_back(pose.T_w_b.translation().head<2>());
  std::vector<double> errors(estimate.size(), std::numeric_limits<double>::quiet_NaN());
  double max_error = 0.0;
  if (ate != nullptr) {
    const UmeyamaResult& a = ate->ape.alignment;
    for (const StampedPose& pose : ate->poses.ref)
      truth_xy.emplace_back((a.rotation.transpose() * (pose.T_w_b.translation() - a.translation) / a.scale).head<2>());
    for (std::size_t k = 0; k < ate->pairs.size(); ++k) errors[ate->pairs[k].est] = ate->ape.errors[k];
    max_error = std::max(ate->ape.stats.max, 1e-6);
  }
  std::vector<Eigen::Vector2d> all_xy = estimate_xy;
  all_xy.insert(all_xy.end(), truth_xy.begin(), truth_xy.end());
  const TopView view(all_xy, area);
  DrawAxes(image, view, area);

  const cv::Mat3b scale = ColourScale();
  for (std::size_t i = 1; i < truth_xy.size(); ++i)
    Line(image, view.ToPixel(truth_xy[i - 1]), view.ToPixel(truth_xy[i]), kGroundTruth, 6);
  for (std::size_t i = 1; i < estimate_xy.size(); ++i) {
    cv::Scalar colour = kEstimate;
    if (ate != nullptr) {
      const double error = 0.5 * (errors[i - 1] + errors[i]);
      colour = std::isfinite(error) ? ScaleColour(scale, error / max_error) : kUnpaired;
    }
    Line(image, view.ToPixel(estimate_xy[i - 1]), view.ToPixel(estimate_xy[i]), colour, 2);
  }
  const cv::Point2d start = view.ToPixel(estimate_xy.front());
  cv::circle(image, Fixed(start), 5 << kShift, kText, 2, cv::LINE_AA, kShift);
  Text(image, "start", {static_cast<int>(start.x) + 9, static_cast<int>(start.y) - 9});

  // Legend, above the plot.
  const int legend_v = 50;
  Line(image, {double(kMarginLeft), legend_v - 5.0}, {kMarginLeft + 30.0, legend_v - 5.0},
       ate != nullptr ? ScaleColour(scale, 0.5) : kEstimate, 2);
  std::string legend = ate != nullptr ? "estimate (colour: ATE error)" : "estimate (no ground truth)";
  Text(image, legend, {kMarginLeft + 38, legend_v});
  if (ate != nullptr) {
    int u = kMarginLeft + 38 + TextWidth(legend) + 24;
    Line(image, {double(u), legend_v - 5.0}, {u + 30.0, legend_v - 5.0}, kGroundTruth, 6);
    legend = "ground truth (SE(3)-aligned)";
    Text(image, legend, {u + 38, legend_v});
    u += 38 + TextWidth(legend) + 24;
    char ate_text[128];
    std::snprintf(ate_text, sizeof(ate_text), "ATE rmse %.3f m = %.3f%% of %.2f m", ate->ape.stats.rmse,
                  ate->ape.rmse_percent, ate->ape.path_length_m);
    Text(image, ate_text, {u, legend_v});
    DrawColourBar(image, scale, max_error, area);
  }
  return image;
}

void WriteTrajectoryPlot(const Trajectory& estimate, const AteEvaluation* ate, const std::string& path,
                         const TrajectoryPlotOptions& options) {
  const cv::Mat3b image = DrawTrajectoryTopView(estimate, ate, options);
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw FileError(path, std::string("cannot write the image: ") + e.what());
  }
  if (!written) throw FileError(path, "cannot write the image");
}

}  // namespace pdlvo
