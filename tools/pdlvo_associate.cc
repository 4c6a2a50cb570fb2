// LiDAR-to-pixel data association and point selection on one frame.
#include <gflags/gflags.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/errors.h"
#include "common/json_writer.h"
#include "dataset_flags.h"
#include "odometry/frontend/depth_evaluation.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "tool_common.h"

DEFINE_string(sequence, "", "Dataset folder (see --format). Required.");
DEFINE_int32(frame, 0, "Frame number (0-based position among the dataset's frames).");
DEFINE_string(rig, "", "Use this rig.yaml instead of the sequence's.");
DEFINE_string(deskew, "none", "'none', or 'groundtruth': deskew the scan with the velocity of the ground truth.");
DEFINE_int32(points, 2000, "Points to select for the whole rig.");
DEFINE_double(max_spread, 0.05, "Reject a candidate when its LiDAR neighbours' depths spread by more than this "
                                "fraction ((max - min) / min).");
DEFINE_double(neighbour_radius, 4.0, "Radius (pixels) of the LiDAR neighbourhood of a candidate.");
DEFINE_double(occlusion_ratio, 0.1, "Drop a projection when one within --occlusion_radius is nearer by this fraction.");
DEFINE_double(occlusion_radius, 1.0, "Radius (pixels) of the occlusion test.");
DEFINE_string(json, "", "Write the results as JSON to this file.");
DEFINE_string(overlay, "", "Write a PNG of all camera images with the points coloured by depth (log scale,\n"
                           "red 1 m to blue 50 m, with a colour bar).");
DEFINE_string(overlay_points, "selected", "What --overlay draws: 'selected' (the keyframe points), or 'all' (every\n"
                                          "LiDAR projection that survives the occlusion test as a dot, the selected\n"
                                          "points as rings).");
DEFINE_double(overlay_scale, 1.0, "Resize the --overlay image by this factor (area averaging), e.g. 0.7 for a README.");

namespace {

// The LiDAR's velocity in its own frame from the ground truth around frame i
// (central difference), for deskewing.
pdlvo::Vector6d GroundTruthTwist(const pdlvo::Dataset& reader, int i) {
  if (!reader.ground_truth() || reader.ground_truth()->size() < 2)
    throw pdlvo::InputError(reader.dir() + ": --deskew=groundtruth needs ground truth");
  const auto& gt = *reader.ground_truth();
  const int n = static_cast<int>(gt.size());
  const int a = std::max(0, std::min(i, n - 1) - 1), b = std::min(n - 1, std::max(i, 0) + 1);
  const Eigen::Isometry3d T_body_lidar = reader.rig().T_body_lidar;
  const Eigen::Isometry3d T_la_lb = (gt[a].T_w_b * T_body_lidar).inverse() * (gt[b].T_w_b * T_body_lidar);
  return pdlvo::SE3Log(T_la_lb) / (gt[b].t - gt[a].t);
}

// Near = red, far = blue, on a log scale from 1 m to 50 m.
cv::Scalar DepthColour(double depth) {
  const double f = std::clamp(std::log(depth) / std::log(50.0), 0.0, 1.0);
  cv::Mat1b level(1, 1, static_cast<uint8_t>(255 * (1.0 - f)));
  cv::Mat colour;
  cv::applyColorMap(level, colour, cv::COLORMAP_JET);
  const cv::Vec3b c = colour.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

// A strip under the images: the depth colours from 1 m to 50 m, labelled.
cv::Mat DepthColourBar(int width) {
  cv::Mat bar(28, width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 40, right = width - 40;
  for (int x = left; x < right; ++x) {
    const double depth = std::exp(std::log(50.0) * (x - left) / (right - left - 1.0));
    cv::line(bar, {x, 2}, {x, 12}, DepthColour(depth));
  }
  for (const double depth : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
    const int x = left + static_cast<int>(std::log(depth) / std::log(50.0) * (right - left - 1));
    char label[16];
    std::snprintf(label, sizeof label, "%g m", depth);
    cv::putText(bar, label, {x - 10, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return bar;
}

cv::Mat Overlay(const pdlvo::Frame& frame, const std::vector<std::vector<pdlvo::LidarProjection>>& projections,
                const std::vector<pdlvo::DepthPoint>& points, bool draw_projections) {
  std::vector<cv::Mat> tiles;
  for (std::size_t c = 0; c < frame.images.size(); ++c) {
    cv::Mat gray = pdlvo::ToGray8(frame.images[c]), bgr;
    cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
    if (draw_projections) {
      for (const pdlvo::LidarProjection& p : projections[c])
        cv::circle(bgr, cv::Point2d(p.pixel.x(), p.pixel.y()), 1, DepthColour(p.depth), cv::FILLED);
    }
    for (const pdlvo::DepthPoint& p : points) {
      if (p.camera != static_cast<int>(c)) continue;
      const cv::Point2d at(p.pixel.x(), p.pixel.y());
      if (draw_projections) {
        cv::circle(bgr, at, 3, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      } else {
        cv::circle(bgr, at, 2, DepthColour(p.depth), cv::FILLED);
      }
    }
    tiles.push_back(bgr);
  }
  cv::Mat images, out;
  cv::hconcat(tiles, images);
  cv::vconcat(images, DepthColourBar(images.cols), out);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  pdlvo::tools::ParseFlags(&argc, &argv,
                           "pdlvo_associate --sequence=DIR [--format=auto|pdlvo|kitti|nclt] --frame=I [--rig=FILE]\n"
                           "                [--json=FILE] [--overlay=FILE.png [--overlay_points=selected|all] [--overlay_scale=F]]\n"
                           "Projects the frame's LiDAR scan into every camera, selects the keyframe points and\n"
                           "prints per camera: LiDAR points in view, selected points and, when the sequence has\n"
                           "ground-truth depth (pdlvo_synth --write_depth), the depth error of the selected points.",
                           {__FILE__, pdlvo::tools::DatasetFlagsSource()});
  return pdlvo::tools::RunTool("pdlvo_associate", [] {
    if (FLAGS_sequence.empty()) throw pdlvo::InputError("--sequence is required (see --help)");
    if (FLAGS_deskew != "none" && FLAGS_deskew != "groundtruth")
      throw pdlvo::InputError("--deskew must be 'none' or 'groundtruth', not '" + FLAGS_deskew + "'");
    if (FLAGS_points < 1) throw pdlvo::InputError("--points must be positive");
    if (FLAGS_overlay_points != "selected" && FLAGS_overlay_points != "all")
      throw pdlvo::InputError("--overlay_points must be 'selected' or 'all', not '" + FLAGS_overlay_points + "'");
    if (!(FLAGS_overlay_scale > 0.0 && FLAGS_overlay_scale <= 1.0))
      throw pdlvo::InputError("--overlay_scale must be within (0, 1]");
    const std::unique_ptr<pdlvo::Dataset> dataset = pdlvo::tools::OpenDatasetFromFlags(FLAGS_sequence);
    pdlvo::tools::ReportDataset(*dataset, "pdlvo_associate");
    const pdlvo::Dataset& reader = *dataset;
    const pdlvo::Rig rig = FLAGS_rig.empty() ? reader.rig() : pdlvo::ReadRigYaml(FLAGS_rig);
    if (rig.num_cameras() != reader.rig().num_cameras())
      throw pdlvo::InputError(FLAGS_rig + ": has " + std::to_string(rig.num_cameras()) + " cameras, the sequence " +
                              std::to_string(reader.rig().num_cameras()));
    const pdlvo::Frame frame = reader.ReadFrame(FLAGS_frame);
    pdlvo::LidarScan scan = frame.scan;
    if (FLAGS_deskew == "groundtruth") scan = pdlvo::DeskewScan(scan, GroundTruthTwist(reader, FLAGS_frame));
    if (scan.size() == 0) std::cerr << "pdlvo_associate: warning: the scan is empty\n";
    pdlvo::ProjectionOptions projection;
    projection.occlusion_ratio = FLAGS_occlusion_ratio;
    projection.occlusion_radius_px = FLAGS_occlusion_radius;
    const auto projections = pdlvo::ProjectScan(scan, rig, projection);
    pdlvo::SelectionOptions selection;
    selection.target_total = FLAGS_points;
    selection.max_relative_spread = FLAGS_max_spread;
    selection.neighbour_radius_px = FLAGS_neighbour_radius;
    pdlvo::SelectionStats stats;
    const auto points = pdlvo::SelectPoints(frame.images, rig, projections, selection, &stats);

    std::printf("%-8s %12s %10s %10s %12s %12s %12s\n", "camera", "lidar_in_view", "candidates", "selected", "median_rel",
                "outliers>5%", "mean_signed");
    std::vector<pdlvo::JsonObjectWriter> cameras;
    int total = 0;
    for (int c = 0; c < rig.num_cameras(); ++c) {
      char name[32];
      std::snprintf(name, sizeof name, "cam%d/%06d.png", c, reader.stamps()[FLAGS_frame].index);
      const std::string depth_file = (std::filesystem::path(FLAGS_sequence) / "depth" / name).string();
      pdlvo::JsonObjectWriter json;
      json.AddInteger("index", c);
      json.AddInteger("lidar_in_view", static_cast<int64_t>(projections[c].size()));
      json.AddInteger("candidates", stats.candidates[c]);
      json.AddInteger("selected", stats.selected[c]);
      json.AddInteger("selected_across_lines", stats.selected_across_lines[c]);
      total += stats.selected[c];
      if (std::filesystem::exists(depth_file)) {
        const cv::Mat depth = cv::imread(depth_file, cv::IMREAD_UNCHANGED);
        if (depth.type() != CV_16UC1) throw pdlvo::FileError(depth_file, "expected a 16-bit depth image");
        const pdlvo::DepthErrorStats e = pdlvo::EvaluateDepth(points, c, depth);
        json.AddNumber("median_rel_err", e.median_rel_err);
        json.AddNumber("outlier_frac", e.outlier_frac);
        json.AddNumber("mean_signed_rel_err", e.mean_signed_rel_err);
        std::printf("%-8d %12zu %10d %10d %12.5f %12.4f %12.5f\n", c, projections[c].size(), stats.candidates[c],
                    stats.selected[c], e.median_rel_err, e.outlier_frac, e.mean_signed_rel_err);
      } else {
        std::printf("%-8d %12zu %10d %10d %12s %12s %12s\n", c, projections[c].size(), stats.candidates[c],
                    stats.selected[c], "-", "-", "-");
      }
      cameras.push_back(json);
    }
    std::printf("selected in total: %d\n", total);
    if (!FLAGS_json.empty()) {
      pdlvo::JsonObjectWriter json;
      json.AddObjectArray("cameras", cameras);
      json.AddInteger("selected_total", total);
      json.WriteFile(FLAGS_json);
    }
    if (!FLAGS_overlay.empty()) {
      cv::Mat overlay = Overlay(frame, projections, points, FLAGS_overlay_points == "all");
      if (FLAGS_overlay_scale < 1.0)
        cv::resize(overlay, overlay, cv::Size(), FLAGS_overlay_scale, FLAGS_overlay_scale, cv::INTER_AREA);
      if (!cv::imwrite(FLAGS_overlay, overlay, {cv::IMWRITE_PNG_COMPRESSION, 9}))
        throw pdlvo::FileError(FLAGS_overlay, "cannot write overlay image");
    }
    return 0;
  });
}
