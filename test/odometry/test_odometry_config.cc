#include "odometry/odometry_config.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "common/errors.h"
#include "testing/read_text.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;

// The written form of `options` (every key, exact numbers).
std::string Written(const OdometryOptions& options, const testing::TempDir& dir) {
  WriteOdometryConfig(options, dir.File("written.yaml"));
  return ReadText(dir.File("written.yaml"));
}

// The message of the InputError that reading `yaml` raises ("" if none).
std::string ReadError(const testing::TempDir& dir, const std::string& yaml) {
  dir.Write("bad.yaml", yaml);
  try {
    ReadOdometryConfig(dir.File("bad.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A value of the same type that every key accepts and that differs from `value`.
YAML::Node Changed(const std::string& key, const YAML::Node& value) {
  if (value.IsSequence()) return YAML::Load("[0, 2]");
  const std::string text = value.as<std::string>();
  if (text == "true" || text == "false") return YAML::Node(text == "true" ? "false" : "true");
  if (key == "loss") return YAML::Node("cauchy");
  if (key == "pattern_size") return YAML::Node(1);
  if (key == "pattern_warp") return YAML::Node(text == "all" ? "none" : "all");
  if (key == "brightness") return YAML::Node("fixed");
  int integer = 0;
  if (YAML::convert<int>::decode(value, integer)) return YAML::Node(integer + 1);
  // Doubles: 0.9 x stays inside every range ([0, 1] fractions, positive values).
  return YAML::Node(0.9 * value.as<double>());
}

TEST(OdometryConfig, WriteThenReadGivesIdenticalOptions) {
  testing::TempDir dir;
  OdometryOptions options;
  options.tracking.cross_view = false;
  options.tracking.cameras = {0, 3};
  options.tracking.loss = "tukey";
  options.tracking.loss_scale = 0.1;  // not exact in binary: must still read back bit for bit
  options.tracking.single_selection_below = 3;
  options.tracking.function_tolerance = 3e-4;
  options.ba.num_threads = 2;
  options.ba.relative_eigenvalue_threshold = 1.0 / 3.0;
  options.projection.max_depth_m = 61.25;
  options.selection.target_total = 1234;
  options.pyramid.min_side = 30;
  options.window_size = 7;
  options.keyframe.flow_t_weight = 1.0 / 7.0;
  options.keyframe.max_gap = 3;
  options.good_rmse_factor = 1.0 + 1e-15;
  WriteOdometryConfig(options, dir.File("a.yaml"), "a comment\nof two lines");
  const OdometryOptions read = ReadOdometryConfig(dir.File("a.yaml"));
  EXPECT_FALSE(read.tracking.cross_view);
  EXPECT_EQ(read.tracking.cameras, (std::vector<int>{0, 3}));
  EXPECT_EQ(read.tracking.loss, "tukey");
  EXPECT_EQ(read.tracking.loss_scale, 0.1);
  EXPECT_EQ(read.tracking.single_selection_below, 3);
  EXPECT_EQ(read.tracking.function_tolerance, 3e-4);
  EXPECT_EQ(read.ba.num_threads, 2);
  EXPECT_EQ(read.ba.relative_eigenvalue_threshold, 1.0 / 3.0);
  EXPECT_EQ(read.projection.max_depth_m, 61.25);
  EXPECT_EQ(read.selection.target_total, 1234);
  EXPECT_EQ(read.pyramid.min_side, 30);
  EXPECT_EQ(read.window_size, 7);
  EXPECT_EQ(read.keyframe.flow_t_weight, 1.0 / 7.0);
  EXPECT_EQ(read.keyframe.max_gap, 3);
  EXPECT_EQ(read.good_rmse_factor, 1.0 + 1e-15);
  // Load -> write -> load -> write: the same text, so every written key survives.
  const std::string first = Written(read, dir);
  EXPECT_EQ(Written(ReadOdometryConfig(dir.File("written.yaml")), dir), first);
  EXPECT_EQ(ReadText(dir.File("a.yaml")).rfind("# a comment\n# of two lines\n", 0), 0u) << ReadText(dir.File("a.yaml"));
}

TEST(OdometryConfig, EveryWrittenKeyIsRead) {
  // Each key of the written defaults, changed alone, must come back changed:
  // no key is written but ignored on reading.
  testing::TempDir dir;
  const std::string defaults = Written(OdometryOptions(), dir);
  const YAML::Node root = YAML::Load(defaults);
  int keys = 0;
  const std::function<void(const YAML::Node&, const std::vector<std::string>&)> visit =
      [&](const YAML::Node& node, const std::vector<std::string>& path) {
        for (const auto& item : node) {
          std::vector<std::string> key_path = path;
          key_path.push_back(item.first.as<std::string>());
          if (item.second.IsMap()) {
            visit(item.second, key_path);
            continue;
          }
          ++keys;
          YAML::Node changed = YAML::Clone(root);
          YAML::Node leaf = key_path.size() == 1 ? changed : changed[key_path[0]];
          leaf[key_path.back()] = Changed(key_path.back(), item.second);
          std::ofstream(dir.File("changed.yaml")) << changed;
          const std::string rewritten = Written(ReadOdometryConfig(dir.File("changed.yaml")), dir);
          EXPECT_NE(rewritten, defaults) << "key " << key_path.back() << " was not read";
          // Exactly one line differs.
          std::istringstream a(defaults), b(rewritten);
          int differing = 0;
          for (std::string la, lb; std::getline(a, la) && std::getline(b, lb);) differing += la != lb;
          EXPECT_EQ(differing, 1) << "key " << key_path.back();
        }
      };
  visit(root, {});
  EXPECT_GE(keys, 45);  // the options of OdometryOptions and its nested structs
}

TEST(OdometryConfig, MissingKeysKeepTheDefaults) {
  testing::TempDir dir;
  dir.Write("c.yaml", "tracking:\n  cross_view: false\nwindow_size: 5\n");
  const OdometryOptions read = ReadOdometryConfig(dir.File("c.yaml"));
  EXPECT_FALSE(read.tracking.cross_view);
  EXPECT_EQ(read.window_size, 5);
  OdometryOptions expected;
  expected.tracking.cross_view = false;
  expected.window_size = 5;
  EXPECT_EQ(Written(read, dir), Written(expected, dir));
}

TEST(OdometryConfig, ErrorsNameTheFileAndTheKey) {
  testing::TempDir dir;
  const struct {
    std::string yaml;
    std::string key;
  } cases[] = {
      {"tracking:\n  loss_scal: 3\n", "'loss_scal'"},       // typo
      {"trackin:\n  loss_scale: 3\n", "'trackin'"},         // unknown section
      {"window_sise: 3\n", "'window_sise'"},
      {"tracking:\n  loss_scale: abc\n", "'loss_scale'"},   // wrong type
      {"tracking:\n  cross_view: 3\n", "'cross_view'"},
      {"tracking:\n  cameras: 2\n", "'cameras'"},
      {"tracking:\n  cameras: [0, 0]\n", "'cameras'"},
      {"tracking: 5\n", "tracking"},
      {"window_size: 6.5\n", "'window_size'"},
      {"ba:\n  loss_scale: .nan\n", "'loss_scale'"},         // non-finite
      {"good_rmse: .inf\n", "'good_rmse'"},
      {"tracking:\n  loss_scale: -1\n", "'loss_scale'"},    // out of range
      {"tracking:\n  min_inlier_fraction: 1.5\n", "'min_inlier_fraction'"},
      {"tracking:\n  pattern_size: 4\n", "'pattern_size'"},
      {"tracking:\n  pattern_warp: affine\n", "'pattern_warp'"},
      {"ba:\n  pattern_warp: cross_view\n", "'pattern_warp'"},  // BA has no cross-view blocks
      {"tracking:\n  function_tolerance: 2\n", "'function_tolerance'"},
      {"tracking:\n  single_selection_below: -1\n", "'single_selection_below'"},
      {"tracking:\n  loss: hubr\n", "'loss'"},
      {"selection:\n  border_px: 1\n", "'border_px'"},
      {"projection:\n  max_depth_m: 0.4\n", "'max_depth_m'"},
      {"window_size: 1\n", "'window_size'"},
      {"pyramid:\n  max_levels: 0\n", "'max_levels'"},
      {"keyframe:\n  max_gap: 0\n", "'max_gap'"},
      {"keyframe:\n  min_visible_fraction: 2\n", "'min_visible_fraction'"},
      {"keyframe_translation_m: 1\n", "'keyframe_translation_m'"},  // the metric rule is gone
      {"ba:\n  analytic: false\n  first_estimate_jacobians: true\n", "'first_estimate_jacobians'"},
  };
  for (const auto& c : cases) {
    const std::string error = ReadError(dir, c.yaml);
    EXPECT_NE(error.find(dir.File("bad.yaml")), std::string::npos) << c.yaml << " -> " << error;
    EXPECT_NE(error.find(c.key), std::string::npos) << c.yaml << " -> " << error;
  }
  EXPECT_NE(ReadError(dir, "tracking:\n  loss: hubr\n").find("huber"), std::string::npos);  // lists the names
  EXPECT_NE(ReadError(dir, "ba:\n  loss_scale: 3\n  x: 1\n").find("ba"), std::string::npos);
  EXPECT_THROW(ReadOdometryConfig(dir.File("missing.yaml")), InputError);
}

}  // namespace
}  // namespace pdlvo
