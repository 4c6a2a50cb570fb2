#include "synthetic/world.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace pdlvo::synthetic {
namespace {

// Lateral extent of the ground layout around the path.
constexpr double kLayoutRadius = 80.0;

class Builder {
 public:
  Builder(const WorldOptions& options, const std::vector<PathSample>& path)
      : options_(options), rng_(options.seed), path_(std::make_shared<PathIndex>(path, kLayoutRadius)) {
    world_.scene = std::make_unique<Scene>();
    world_.path = path_;
  }

  World Build() {
    if (options_.kind == WorldOptions::Kind::kCampus) {
      BuildCampusGround();
      for (double side : {1.0, -1.0}) {
        BuildBuildings(side);
        BuildStreetFurniture(side);
      }
    } else {
      BuildIndoor();
    }
    BuildBlankWalls();
    world_.scene->Build();
    return std::move(world_);
  }

 private:
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }

  int NewMaterial(TextureKind texture, float albedo, float contrast = 1.0f, float specular = 0.0f,
                  float emission = 0.0f, float lidar = 0.3f) {
    Material m;
    m.texture = texture;
    m.seed = static_cast<uint32_t>(rng_());
    m.albedo = albedo;
    m.contrast = contrast;
    m.specular = specular;
    m.emission = emission;
    m.lidar_reflectivity = lidar;
    return world_.scene->AddMaterial(m);
  }

  bool InBlankRange(double along) const {
    return std::any_of(options_.blank_ranges_m.begin(), options_.blank_ranges_m.end(),
                       [along](const auto& range) { return along >= range.first && along <= range.second; });
  }

  // Pose of a point at `along` metres of travel, `lateral` to the left.
  void PlaceAlong(double along, double lateral, Eigen::Vector2d* xy, double* heading) const {
    const auto& path = path_->path();
    std::size_t i = 0;
    while (i + 1 < path.size() && path[i + 1].distance < along) ++i;
    const PathSample& s = path[i];
    const double extra = along - s.distance;
    *heading = s.heading;
    const Eigen::Vector2d dir(std::cos(s.heading), std::sin(s.heading));
    *xy = s.position + extra * dir + lateral * Eigen::Vector2d(-dir.y(), dir.x());
  }

  // True if every point of the box footprint (corners and edge midpoints) is
  // at least `clearance` from the path.
  bool Clear(const OrientedBox& box, double clearance) const {
    const double c = std::cos(box.yaw), s = std::sin(box.yaw);
    for (double fx : {-1.0, 0.0, 1.0}) {
      for (double fy : {-1.0, 0.0, 1.0}) {
        const Eigen::Vector2d local(fx * box.half_size.x(), fy * box.half_size.y());
        const Eigen::Vector2d p = box.center.head<2>() + Eigen::Vector2d(c * local.x() - s * local.y(),
                                                                        s * local.x() + c * local.y());
        if (path_->Distance(p) < clearance) return false;
      }
    }
    return true;
  }

  void BuildCampusGround() {
    const int asphalt = NewMaterial(TextureKind::kAsphalt, 0.22f, 1.0f, 0.0f, 0.0f, 0.15f);
    const int marking = NewMaterial(TextureKind::kRoadMarking, 0.85f, 1.0f, 0.0f, 0.0f, 0.8f);
    const int sidewalk = NewMaterial(TextureKind::kConcrete, 0.5f, 1.0f, 0.0f, 0.0f, 0.3f);
    const int grass = NewMaterial(TextureKind::kGrass, 0.3f, 1.0f, 0.0f, 0.0f, 0.4f);
    const double w = options_.road_half_width_m;
    std::shared_ptr<const PathIndex> path = path_;
    world_.scene->AddPlane(0.0, false, [=](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
      double along, lateral;
      *uv = xy;
      if (!path->Locate(xy, &along, &lateral)) return grass;
      const double a = std::abs(lateral);
      if (a < w) {
        const bool centre_dash = a < 0.07 && std::fmod(along, 6.0) < 3.0;
        const bool edge_line = std::abs(a - (w - 0.3)) < 0.06;
        if (centre_dash || edge_line) {
          *uv = Eigen::Vector2d(along, lateral);
          return marking;
        }
        return asphalt;
      }
      return a < w + 2.0 ? sidewalk : grass;
    });
  }

  void BuildBuildings(double side) {
    const TextureKind facades[] = {TextureKind::kBrick, TextureKind::kWindowFacade, TextureKind::kConcrete,
                                   TextureKind::kWindowFacade};
    const double total = path_->path().back().distance;
    const double sidewalk_edge = options_.road_half_width_m + 2.0;
    for (double along = Uniform(0.0, 6.0) - 10.0; along < total + 10.0;) {
      const double length = Uniform(8.0, 26.0), depth = Uniform(6.0, 14.0), height = Uniform(4.0, 15.0);
      const double setback = Uniform(options_.min_setback_m, options_.max_setback_m);
      Eigen::Vector2d xy;
      double heading;
      PlaceAlong(along + 0.5 * length, side * (sidewalk_edge + setback + 0.5 * depth), &xy, &heading);
      const OrientedBox box{Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height),
                            Eigen::Vector3d(0.5 * length, 0.5 * depth, 0.5 * height), heading};
      const bool blank = InBlankRange(along + 0.5 * length);
      const TextureKind facade = blank ? TextureKind::kBlank : facades[rng_() % 4];
      const int material = NewMaterial(facade, static_cast<float>(Uniform(0.3, 0.65)), 1.0f, 0.0f, 0.0f, 0.35f);
      if (Clear(box, sidewalk_edge + 1.0)) world_.scene->AddBox(box, material);
      along += length + Uniform(0.3, 2.0) * options_.building_gap_m;
    }
  }

  void BuildStreetFurniture(double side) {
    const double total = path_->path().back().distance;
    const double w = options_.road_half_width_m;
    const int bark = NewMaterial(TextureKind::kBark, 0.25f);
    const int metal = NewMaterial(TextureKind::kMetal, 0.4f, 1.0f, 0.0f, 0.0f, 0.6f);
    const int wall = NewMaterial(TextureKind::kConcrete, 0.45f);
    for (double along = Uniform(0.0, options_.tree_spacing_m); along < total; along += options_.tree_spacing_m * Uniform(0.6, 1.4)) {
      Eigen::Vector2d xy;
      double heading;
      PlaceAlong(along, side * (w + 2.0 + Uniform(1.0, 3.0)), &xy, &heading);
      if (path_->Distance(xy) < w + 2.5) continue;
      const double trunk = Uniform(2.2, 3.5), crown = Uniform(1.4, 2.4);
      world_.scene->AddCylinder(xy, Uniform(0.12, 0.25), 0.0, trunk + 0.5 * crown, bark);
      const int foliage = NewMaterial(TextureKind::kFoliage, static_cast<float>(Uniform(0.15, 0.3)), 1.0f, 0.0f, 0.0f, 0.25f);
      world_.scene->AddSphere(Eigen::Vector3d(xy.x(), xy.y(), trunk + 0.8 * crown), crown, foliage);
    }
    for (double along = Uniform(0.0, options_.pole_spacing_m); along < total; along += options_.pole_spacing_m * Uniform(0.7, 1.3)) {
      Eigen::Vector2d xy;
      double heading;
      PlaceAlong(along, side * (w + 0.8), &xy, &heading);
      if (path_->Distance(xy) < w + 0.5) continue;
      const double height = Uniform(4.5, 7.0);
      world_.scene->AddCylinder(xy, 0.08, 0.0, height, metal);
      if (Chance(0.5)) {  // a sign on the pole, facing the road
        const int sign = NewMaterial(TextureKind::kSign, 0.5f, 1.0f, 0.0f, 0.0f, 0.9f);
        const Eigen::Vector2d offset = 0.1 * Eigen::Vector2d(-std::sin(heading), std::cos(heading)) * -side;
        world_.scene->AddBox(OrientedBox{Eigen::Vector3d(xy.x() + offset.x(), xy.y() + offset.y(), 2.6),
                                         Eigen::Vector3d(0.4, 0.03, 0.35), heading},
                             sign);
      }
    }
    for (double along = 0.0; along < total; along += 10.0) {
      if (!Chance(options_.car_probability)) continue;
      Eigen::Vector2d xy;
      double heading;
      PlaceAlong(along, side * (w - 1.1), &xy, &heading);
      const OrientedBox car{Eigen::Vector3d(xy.x(), xy.y(), 0.75), Eigen::Vector3d(2.25, 0.9, 0.75), heading};
      if (!Clear(car, 1.2)) continue;
      const int paint = NewMaterial(TextureKind::kCarBody, static_cast<float>(Uniform(0.1, 0.8)), 1.0f, 0.3f, 0.0f, 0.7f);
      world_.scene->AddBox(car, paint);
    }
    for (double along = Uniform(0.0, 40.0); along < total; along += Uniform(40.0, 90.0)) {
      const double length = Uniform(8.0, 20.0);
      Eigen::Vector2d xy;
      double heading;
      PlaceAlong(along + 0.5 * length, side * (w + 3.0), &xy, &heading);
      const OrientedBox low_wall{Eigen::Vector3d(xy.x(), xy.y(), 0.5), Eigen::Vector3d(0.5 * length, 0.15, 0.5), heading};
      if (Clear(low_wall, w + 2.0)) world_.scene->AddBox(low_wall, wall);
    }
  }

  void BuildIndoor() {
    const double w = options_.road_half_width_m;
    const int tile = NewMaterial(TextureKind::kFloorTile, 0.45f);
    const int glossy = NewMaterial(TextureKind::kFloorTile, 0.5f, 0.6f, 0.8f);
    const int ceiling = NewMaterial(TextureKind::kCeiling, 0.7f);
    const int lamp = NewMaterial(TextureKind::kBlank, 0.9f, 0.1f, 0.0f, 3.0f);
    const double glossy_fraction = options_.glossy_fraction;
    const unsigned seed = options_.seed;
    std::shared_ptr<const PathIndex> path = path_;
    world_.scene->AddPlane(0.0, false, [=](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
      *uv = xy;
      // Glossy 2 m patches chosen by a hash of the patch index.
      const long gx = static_cast<long>(std::floor(xy.x() / 2.0)), gy = static_cast<long>(std::floor(xy.y() / 2.0));
      const unsigned h = static_cast<unsigned>(gx * 73856093L ^ gy * 19349663L) ^ (seed * 83492791u);
      return (h % 1000) < glossy_fraction * 1000 ? glossy : tile;
    });
    world_.scene->AddPlane(3.0, true, [=](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
      *uv = xy;
      double along, lateral;
      if (path->Locate(xy, &along, &lateral) && std::abs(lateral) < 0.3 && std::fmod(along, 4.0) < 1.2) return lamp;
      return ceiling;
    });
    const double total = path_->path().back().distance;
    for (double side : {1.0, -1.0}) {
      for (double along = -2.0; along < total + 2.0;) {
        const double length = Uniform(1.0, 4.0);
        Eigen::Vector2d xy;
        double heading;
        PlaceAlong(along + 0.5 * length, side * (w + 0.1), &xy, &heading);
        const OrientedBox panel{Eigen::Vector3d(xy.x(), xy.y(), 1.5), Eigen::Vector3d(0.5 * length, 0.1, 1.5), heading};
        TextureKind kind = Chance(0.2) ? TextureKind::kDoor : TextureKind::kIndoorWall;
        if (InBlankRange(along)) kind = TextureKind::kBlank;
        const int material = NewMaterial(kind, static_cast<float>(Uniform(0.45, 0.75)));
        if (Clear(panel, w - 0.3)) world_.scene->AddBox(panel, material);
        along += length;
      }
    }
  }

  void BuildBlankWalls() {
    const auto& path = path_->path();
    const int blank = NewMaterial(TextureKind::kBlank, 0.6f);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const bool turn_in_place = path[i + 1].distance - path[i].distance < 0.01 &&
                                 std::abs(path[i + 1].heading - path[i].heading) > 0.1;
      if (!turn_in_place || !InBlankRange(path[i].distance)) continue;
      // Facing the incoming direction, 4 m ahead; skip if it would block the path.
      const Eigen::Vector2d dir(std::cos(path[i].heading), std::sin(path[i].heading));
      const Eigen::Vector2d c = path[i].position + 4.5 * dir;
      const OrientedBox wall{Eigen::Vector3d(c.x(), c.y(), 3.0), Eigen::Vector3d(0.25, 8.0, 3.0), path[i].heading};
      if (Clear(wall, 1.5)) world_.scene->AddBox(wall, blank);
      while (i + 1 < path.size() && path[i + 1].distance - path[i].distance < 0.01) ++i;
    }
  }

  const WorldOptions& options_;
  std::mt19937 rng_;
  std::shared_ptr<PathIndex> path_;
  World world_;
};

}  // namespace

World BuildWorld(const WorldOptions& options, const std::vector<PathSample>& path) {
  CHECK(!path.empty());
  return Builder(options, path).Build();
}

}  // namespace pdlvo::synthetic
