#include "odometry/odometry_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "common/read_file.h"
#include "common/yaml_util.h"
#include "factors/loss_factory.h"

namespace pdlvo {
namespace {

constexpr int kIntMax = std::numeric_limits<int>::max();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string ReadLossName(StrictYamlMap& map, const std::string& default_name) {
  std::string name = map.GetString("loss", default_name);
  const std::vector<std::string>& names = LossNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    map.Fail("loss", "is '" + name + "', not one of " + list);
  }
  return name;
}

std::string ReadBrightnessMode(StrictYamlMap& map, const std::string& default_mode) {
  const std::string mode = map.GetString("brightness", default_mode);
  if (mode != "estimated" && mode != "fixed") map.Fail("brightness", "is '" + mode + "', not estimated or fixed");
  return mode;
}

void ReadTracking(StrictYamlMap& map, TrackingOptions* o) {
  o->cross_view = map.GetBool("cross_view", o->cross_view);
  o->cameras = map.GetInts("cameras", o->cameras);
  for (std::size_t i = 0; i < o->cameras.size(); ++i) {
    if (o->cameras[i] < 0) map.Fail("cameras", "holds a negative camera index");
    if (std::count(o->cameras.begin(), o->cameras.end(), o->cameras[i]) > 1)
      map.Fail("cameras", "lists camera " + std::to_string(o->cameras[i]) + " twice");
  }
  o->loss = ReadLossName(map, o->loss);
  o->loss_scale = map.GetPositiveDouble("loss_scale", o->loss_scale);
  o->gradient_weight = map.GetDoubleInRange("gradient_weight", o->gradient_weight, 0.0, 1e9);
  o->pattern_size = map.GetInt("pattern_size", o->pattern_size);
  if (o->pattern_size != 8 && o->pattern_size != 1) map.Fail("pattern_size", "must be 8 or 1");
  o->pattern_warp = map.GetString("pattern_warp", o->pattern_warp);
  if (o->pattern_warp != "none" && o->pattern_warp != "cross_view" && o->pattern_warp != "all")
    map.Fail("pattern_warp", "is '" + o->pattern_warp + "', not one of none, cross_view, all");
  o->max_levels = map.GetIntInRange("max_levels", o->max_levels, 1, kIntMax);
  o->iterations_per_solve = map.GetIntInRange("iterations_per_solve", o->iterations_per_solve, 1, kIntMax);
  o->reselections = map.GetIntInRange("reselections", o->reselections, 1, kIntMax);
  o->single_selection_below = map.GetIntInRange("single_selection_below", o->single_selection_below, 0, kIntMax);
  o->function_tolerance = map.GetDoubleInRange("function_tolerance", o->function_tolerance, 0.0, 1.0);
  o->parameter_tolerance = map.GetDoubleInRange("parameter_tolerance", o->parameter_tolerance, 0.0, 1.0);
  o->max_coarse_stride = map.GetIntInRange("max_coarse_stride", o->max_coarse_stride, 1, kIntMax);
  o->outlier_rms = map.GetPositiveDouble("outlier_rms", o->outlier_rms);
  o->saturation = map.GetPositiveDouble("saturation", o->saturation);
  o->max_rmse = map.GetPositiveDouble("max_rmse", o->max_rmse);
  o->min_residuals = map.GetIntInRange("min_residuals", o->min_residuals, 1, kIntMax);
  o->min_inlier_fraction = map.GetDoubleInRange("min_inlier_fraction", o->min_inlier_fraction, 0.0, 1.0);
  o->min_explained_variance = map.GetDoubleInRange("min_explained_variance", o->min_explained_variance, -1e9, 1.0);
  o->brightness = ReadBrightnessMode(map, o->brightness);
  o->analytic = map.GetBool("analytic", o->analytic);
  o->square_root_batch = map.GetBool("square_root_batch", o->square_root_batch);
}

void ReadBA(StrictYamlMap& map, WindowBAOptions* o) {
  o->loss = ReadLossName(map, o->loss);
  o->loss_scale = map.GetPositiveDouble("loss_scale", o->loss_scale);
  o->gradient_weight = map.GetDoubleInRange("gradient_weight", o->gradient_weight, 0.0, 1e9);
  o->max_levels = map.GetIntInRange("max_levels", o->max_levels, 1, kIntMax);
  o->iterations_per_level = map.GetIntInRange("iterations_per_level", o->iterations_per_level, 1, kIntMax);
  o->reselections = map.GetIntInRange("reselections", o->reselections, 1, kIntMax);
  o->outlier_rms = map.GetPositiveDouble("outlier_rms", o->outlier_rms);
  o->saturation = map.GetPositiveDouble("saturation", o->saturation);
  o->relative_eigenvalue_threshold =
      map.GetDoubleInRange("relative_eigenvalue_threshold", o->relative_eigenvalue_threshold, 0.0, 1.0);
  o->marginalize_min_overlap = map.GetDoubleInRange("marginalize_min_overlap", o->marginalize_min_overlap, 0.0, 1.0);
  o->brightness = ReadBrightnessMode(map, o->brightness);
  o->pattern_warp = map.GetString("pattern_warp", o->pattern_warp);
  if (o->pattern_warp != "none" && o->pattern_warp != "all")
    map.Fail("pattern_warp", "is '" + o->pattern_warp + "', not none or all");
  o->analytic = map.GetBool("analytic", o->analytic);
  o->square_root_batch = map.GetBool("square_root_batch", o->square_root_batch);
  o->first_estimate_jacobians = map.GetBool("first_estimate_jacobians", o->first_estimate_jacobians);
  if (o->first_estimate_jacobians && !o->analytic)
    map.Fail("first_estimate_jacobians", "needs analytic: true (automatic derivatives take the current estimate)");
  o->num_threads = map.GetIntInRange("num_threads", o->num_threads, 1, 64);
}

void ReadProjection(StrictYamlMap& map, ProjectionOptions* o) {
  o->min_depth_m = map.GetPositiveDouble("min_depth_m", o->min_depth_m);
  o->max_depth_m = map.GetPositiveDouble("max_depth_m", o->max_depth_m);
  if (o->max_depth_m <= o->min_depth_m) map.Fail("max_depth_m", "must be greater than min_depth_m");
  o->occlusion_radius_px = map.GetDoubleInRange("occlusion_radius_px", o->occlusion_radius_px, 0.0, kInf);
  o->occlusion_ratio = map.GetDoubleInRange("occlusion_ratio", o->occlusion_ratio, 0.0, 1.0);
}

void ReadSelection(StrictYamlMap& map, SelectionOptions* o) {
  o->target_total = map.GetIntInRange("target_total", o->target_total, 1, kIntMax);
  o->gradient_offset = map.GetDoubleInRange("gradient_offset", o->gradient_offset, 0.0, kInf);
  o->block_size = map.GetIntInRange("block_size", o->block_size, 1, kIntMax);
  o->neighbour_radius_px = map.GetDoubleInRange("neighbour_radius_px", o->neighbour_radius_px, 0.0, kInf);
  o->neighbour_spacings = map.GetDoubleInRange("neighbour_spacings", o->neighbour_spacings, 0.0, kInf);
  o->min_neighbours = map.GetIntInRange("min_neighbours", o->min_neighbours, 0, kIntMax);
  o->line_spacings = map.GetDoubleInRange("line_spacings", o->line_spacings, 0.0, kInf);
  o->max_relative_spread = map.GetDoubleInRange("max_relative_spread", o->max_relative_spread, 0.0, kInf);
  // The selection reads a 5x5 neighbourhood, the 8-pixel pattern reaches 2 pixels out.
  o->border_px = map.GetIntInRange("border_px", o->border_px, 2, kIntMax);
  o->saturation = map.GetPositiveDouble("saturation", o->saturation);
  o->footprint_from_level =
      map.GetIntInRange("footprint_from_level", o->footprint_from_level, 0, kMaxCoarseDepthLevels);
  o->footprint_radius = map.GetPositiveDouble("footprint_radius", o->footprint_radius);
}

void ReadPyramid(StrictYamlMap& map, PyramidOptions* o) {
  o->max_levels = map.GetIntInRange("max_levels", o->max_levels, 1, kIntMax);
  // Smaller levels leave no room for the pattern.
  o->min_side = map.GetIntInRange("min_side", o->min_side, 8, kIntMax);
}

void ReadKeyframe(StrictYamlMap& map, KeyframeCriteria* o) {
  o->flow_t_weight = map.GetDoubleInRange("flow_t_weight", o->flow_t_weight, 0.0, kInf);
  o->flow_rt_weight = map.GetDoubleInRange("flow_rt_weight", o->flow_rt_weight, 0.0, kInf);
  o->brightness_weight = map.GetDoubleInRange("brightness_weight", o->brightness_weight, 0.0, kInf);
  o->min_visible_fraction = map.GetDoubleInRange("min_visible_fraction", o->min_visible_fraction, 0.0, 1.0);
  o->min_inlier_fraction = map.GetDoubleInRange("min_inlier_fraction", o->min_inlier_fraction, 0.0, 1.0);
  o->max_gap = map.GetIntInRange("max_gap", o->max_gap, 1, kIntMax);
}

// Reads section `key` of `map` with `read`, when it is there.
template <typename Options, typename Reader>
void ReadSection(StrictYamlMap& map, const std::string& key, Reader read, Options* options) {
  if (!map.Has(key)) return;
  StrictYamlMap section(map.GetNode(key), map.where() + ": " + key);
  read(section, options);
  section.RejectUnknownKeys();
}

// Emitter helpers: numbers in their shortest exact form.
void Put(YAML::Emitter& out, const char* key, double value) {
  out << YAML::Key << key << YAML::Value << ExactNumberText(value);
}
void Put(YAML::Emitter& out, const char* key, int value) { out << YAML::Key << key << YAML::Value << value; }
void PutBool(YAML::Emitter& out, const char* key, bool value) { out << YAML::Key << key << YAML::Value << value; }
void PutString(YAML::Emitter& out, const char* key, const std::string& value) {
  out << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << value;
}

void WriteTracking(const TrackingOptions& o, YAML::Emitter& out) {
  out << YAML::Key << "tracking" << YAML::Value << YAML::BeginMap;
  PutBool(out, "cross_view", o.cross_view);
  out << YAML::Key << "cameras" << YAML::Value << YAML::Flow << o.cameras;
  PutString(out, "loss", o.loss);
  Put(out, "loss_scale", o.loss_scale);
  Put(out, "gradient_weight", o.gradient_weight);
  Put(out, "pattern_size", o.pattern_size);
  PutString(out, "pattern_warp", o.pattern_warp);
  Put(out, "max_levels", o.max_levels);
  Put(out, "iterations_per_solve", o.iterations_per_solve);
  Put(out, "reselections", o.reselections);
  Put(out, "single_selection_below", o.single_selection_below);
  Put(out, "function_tolerance", o.function_tolerance);
  Put(out, "parameter_tolerance", o.parameter_tolerance);
  Put(out, "max_coarse_stride", o.max_coarse_stride);
  Put(out, "outlier_rms", o.outlier_rms);
  Put(out, "saturation", o.saturation);
  Put(out, "max_rmse", o.max_rmse);
  Put(out, "min_residuals", o.min_residuals);
  Put(out, "min_inlier_fraction", o.min_inlier_fraction);
  Put(out, "min_explained_variance", o.min_explained_variance);
  PutString(out, "brightness", o.brightness);
  PutBool(out, "analytic", o.analytic);
  PutBool(out, "square_root_batch", o.square_root_batch);
  out << YAML::EndMap;
}

void WriteBA(const WindowBAOptions& o, YAML::Emitter& out) {
  out << YAML::Key << "ba" << YAML::Value << YAML::BeginMap;
  PutString(out, "loss", o.loss);
  Put(out, "loss_scale", o.loss_scale);
  Put(out, "gradient_weight", o.gradient_weight);
  Put(out, "max_levels", o.max_levels);
  Put(out, "iterations_per_level", o.iterations_per_level);
  Put(out, "reselections", o.reselections);
  Put(out, "outlier_rms", o.outlier_rms);
  Put(out, "saturation", o.saturation);
  Put(out, "relative_eigenvalue_threshold", o.relative_eigenvalue_threshold);
  Put(out, "marginalize_min_overlap", o.marginalize_min_overlap);
  PutString(out, "brightness", o.brightness);
  PutString(out, "pattern_warp", o.pattern_warp);
  PutBool(out, "analytic", o.analytic);
  PutBool(out, "square_root_batch", o.square_root_batch);
  PutBool(out, "first_estimate_jacobians", o.first_estimate_jacobians);
  Put(out, "num_threads", o.num_threads);
  out << YAML::EndMap;
}

void WriteProjection(const ProjectionOptions& o, YAML::Emitter& out) {
  out << YAML::Key << "projection" << YAML::Value << YAML::BeginMap;
  Put(out, "min_depth_m", o.min_depth_m);
  Put(out, "max_depth_m", o.max_depth_m);
  Put(out, "occlusion_radius_px", o.occlusion_radius_px);
  Put(out, "occlusion_ratio", o.occlusion_ratio);
  out << YAML::EndMap;
}

void WriteSelection(const SelectionOptions& o, YAML::Emitter& out) {
  out << YAML::Key << "selection" << YAML::Value << YAML::BeginMap;
  Put(out, "target_total", o.target_total);
  Put(out, "gradient_offset", o.gradient_offset);
  Put(out, "block_size", o.block_size);
  Put(out, "neighbour_radius_px", o.neighbour_radius_px);
  Put(out, "neighbour_spacings", o.neighbour_spacings);
  Put(out, "min_neighbours", o.min_neighbours);
  Put(out, "line_spacings", o.line_spacings);
  Put(out, "max_relative_spread", o.max_relative_spread);
  Put(out, "border_px", o.border_px);
  Put(out, "saturation", o.saturation);
  Put(out, "footprint_from_level", o.footprint_from_level);
  Put(out, "footprint_radius", o.footprint_radius);
  out << YAML::EndMap;
}

void WritePyramid(const PyramidOptions& o, YAML::Emitter& out) {
  out << YAML::Key << "pyramid" << YAML::Value << YAML::BeginMap;
  Put(out, "max_levels", o.max_levels);
  Put(out, "min_side", o.min_side);
  out << YAML::EndMap;
}

void WriteKeyframe(const KeyframeCriteria& o, YAML::Emitter& out) {
  out << YAML::Key << "keyframe" << YAML::Value << YAML::BeginMap;
  Put(out, "flow_t_weight", o.flow_t_weight);
  Put(out, "flow_rt_weight", o.flow_rt_weight);
  Put(out, "brightness_weight", o.brightness_weight);
  Put(out, "min_visible_fraction", o.min_visible_fraction);
  Put(out, "min_inlier_fraction", o.min_inlier_fraction);
  Put(out, "max_gap", o.max_gap);
  out << YAML::EndMap;
}

}  // namespace

OdometryOptions ReadOdometryConfig(const std::string& path) {
  return ParseOdometryConfig(ReadFileBytes(path), path);
}

OdometryOptions ParseOdometryConfig(const std::string& text, const std::string& path) {
  OdometryOptions o;
  StrictYamlMap map(ParseYamlText(text, path), path);
  ReadSection(map, "tracking", ReadTracking, &o.tracking);
  ReadSection(map, "ba", ReadBA, &o.ba);
  ReadSection(map, "projection", ReadProjection, &o.projection);
  ReadSection(map, "selection", ReadSelection, &o.selection);
  ReadSection(map, "pyramid", ReadPyramid, &o.pyramid);
  o.ba_points_per_keyframe = map.GetIntInRange("ba_points_per_keyframe", o.ba_points_per_keyframe, 1, kIntMax);
  o.window_size = map.GetIntInRange("window_size", o.window_size, 2, kIntMax);
  o.run_ba = map.GetBool("run_ba", o.run_ba);
  o.mapping_thread = map.GetBool("mapping_thread", o.mapping_thread);
  ReadSection(map, "keyframe", ReadKeyframe, &o.keyframe);
  o.min_keyframe_points = map.GetIntInRange("min_keyframe_points", o.min_keyframe_points, 1, kIntMax);
  o.min_image_mean = map.GetDoubleInRange("min_image_mean", o.min_image_mean, 0.0, 255.0);
  o.good_rmse = map.GetPositiveDouble("good_rmse", o.good_rmse);
  o.good_rmse_factor = map.GetPositiveDouble("good_rmse_factor", o.good_rmse_factor);
  o.deskew_scans = map.GetBool("deskew_scans", o.deskew_scans);
  o.compensate_time_offsets = map.GetBool("compensate_time_offsets", o.compensate_time_offsets);
  map.RejectUnknownKeys();
  return o;
}

void WriteOdometryConfig(const OdometryOptions& o, const std::string& path, const std::string& comment) {
  YAML::Emitter out;
  if (!comment.empty()) out << YAML::Comment(comment) << YAML::Newline;
  out << YAML::BeginMap;
  WriteTracking(o.tracking, out);
  WriteBA(o.ba, out);
  WriteProjection(o.projection, out);
  WriteSelection(o.selection, out);
  Put(out, "ba_points_per_keyframe", o.ba_points_per_keyframe);
  WritePyramid(o.pyramid, out);
  Put(out, "window_size", o.window_size);
  PutBool(out, "run_ba", o.run_ba);
  PutBool(out, "mapping_thread", o.mapping_thread);
  WriteKeyframe(o.keyframe, out);
  Put(out, "min_keyframe_points", o.min_keyframe_points);
  Put(out, "min_image_mean", o.min_image_mean);
  Put(out, "good_rmse", o.good_rmse);
  Put(out, "good_rmse_factor", o.good_rmse_factor);
  PutBool(out, "deskew_scans", o.deskew_scans);
  PutBool(out, "compensate_time_offsets", o.compensate_time_offsets);
  out << YAML::EndMap;
  if (!out.good()) throw FileError(path, "cannot format the config: " + out.GetLastError());
  std::ofstream file(path);
  if (!file) throw FileError(path, "cannot open for writing");
  file << out.c_str() << "\n";
  if (!file) throw FileError(path, "write failed");
}

}  // namespace pdlvo
