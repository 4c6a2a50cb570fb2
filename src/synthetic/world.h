#pragma once
// Procedural worlds laid out around the vehicle path, deterministic from a
// seed: an outdoor campus (road with markings, sidewalks, grass, building
// blocks with facades, trees, poles, signs, parked cars, low walls) or an
// indoor scene (corridor walls with doors and posters, tiled floor with
// glossy patches, ceiling with lamps).
#include <memory>
#include <utility>
#include <vector>

#include "synthetic/motion.h"
#include "synthetic/path_index.h"
#include "synthetic/scene.h"

namespace pdlvo::synthetic {

struct WorldOptions {
  enum class Kind { kCampus, kIndoor };
  Kind kind = Kind::kCampus;
  unsigned seed = 1;
  double road_half_width_m = 3.5;     // campus; indoor: half the corridor width
  double min_setback_m = 4.0;         // building facade beyond the sidewalk
  double max_setback_m = 12.0;
  double building_gap_m = 4.0;        // mean gap between buildings
  double tree_spacing_m = 14.0;
  double pole_spacing_m = 30.0;
  double car_probability = 0.25;      // per 10 m of road side
  double glossy_fraction = 0.2;       // indoor floor tiles that are glossy
  // Along-path distance ranges (m) whose facades are blank; a turn in place
  // inside such a range gets a blank wall ahead of the incoming heading.
  std::vector<std::pair<double, double>> blank_ranges_m;
};

struct World {
  std::unique_ptr<Scene> scene;
  std::shared_ptr<const PathIndex> path;
};

World BuildWorld(const WorldOptions& options, const std::vector<PathSample>& path);

}  // namespace pdlvo::synthetic
