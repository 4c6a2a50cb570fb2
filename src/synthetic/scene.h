#pragma once
// The geometry of the synthetic world: oriented boxes, vertical cylinders,
// spheres and horizontal planes, intersected exactly by rays through a BVH.
// World frame: z up, metres.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <functional>
#include <vector>

#include "synthetic/material.h"

namespace pdlvo::synthetic {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit length
};

struct SurfaceHit {
  double distance = 0.0;  // along the ray, metres
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, facing the ray origin
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();       // texture coordinates, metres
  int material = -1;                                   // index into Scene::materials()
};

// An axis-aligned box in its own frame (centre, half sizes) placed with a yaw
// about z.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Ones();
  double yaw = 0.0;  // radians
};

// The ground z = 0 (or a ceiling z = height seen from below) whose material
// depends on position: the layout maps (x, y) to a material index and the
// texture coordinates there.
using PlaneLayout = std::function<int(const Eigen::Vector2d& xy, Eigen::Vector2d* uv)>;

class Scene {
 public:
  int AddMaterial(const Material& material);
  void AddBox(const OrientedBox& box, int material);
  // Vertical cylinder from z0 to z1.
  void AddCylinder(const Eigen::Vector2d& center_xy, double radius, double z0, double z1, int material);
  void AddSphere(const Eigen::Vector3d& center, double radius, int material);
  // Horizontal plane at height z, visible from below if facing_down (a ceiling).
  void AddPlane(double z, bool facing_down, PlaneLayout layout);

  // Call after the last Add*; builds the acceleration structure.
  void Build();

  // Nearest hit with distance in (min_distance, max_distance]; false if none.
  bool Intersect(const Ray& ray, double max_distance, SurfaceHit* hit, double min_distance = 1e-6) const;

  const Material& material(int index) const { return materials_.at(index); }
  const std::vector<Material>& materials() const { return materials_; }
  std::size_t num_primitives() const { return primitives_.size(); }

 private:
  enum class Shape : uint8_t { kBox, kCylinder, kSphere };
  struct Primitive {
    Shape shape;
    int material;
    Eigen::Vector3d center;     // box/sphere centre; cylinder (x, y, (z0 + z1) / 2)
    Eigen::Vector3d half_size;  // box half sizes; cylinder (r, r, (z1 - z0) / 2); sphere (r, r, r)
    double cos_yaw = 1.0, sin_yaw = 0.0;
    Eigen::AlignedBox3d bounds;
  };
  struct Plane {
    double z;
    bool facing_down;
    PlaneLayout layout;
  };
  struct BvhNode {
    Eigen::AlignedBox3d bounds;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int first = 0, count = 0;   // primitive range of a leaf (into order_)
  };

  bool IntersectPrimitive(const Primitive& p, const Ray& ray, double t_min, double t_max, SurfaceHit* hit) const;
  int BuildNode(int first, int count);

  std::vector<Material> materials_;
  std::vector<Primitive> primitives_;
  std::vector<int> order_;
  std::vector<BvhNode> nodes_;
  std::vector<Plane> planes_;
};

}  // namespace pdlvo::synthetic
