#include "synthetic/scene.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdlvo::synthetic {
namespace {

constexpr int kLeafSize = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Slab test of a ray against an axis-aligned box; returns the entry distance
// or infinity.
double RayBoxEntry(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
                   double t_min, double t_max) {
  for (int a = 0; a < 3; ++a) {
    double t0 = (box.min()[a] - origin[a]) * inv_dir[a];
    double t1 = (box.max()[a] - origin[a]) * inv_dir[a];
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return kInf;
  }
  return t_min;
}

Eigen::Vector3d SafeInverse(const Eigen::Vector3d& d) {
  Eigen::Vector3d inv;
  for (int a = 0; a < 3; ++a) inv[a] = d[a] != 0.0 ? 1.0 / d[a] : std::copysign(kInf, d[a]);
  return inv;
}

}  // namespace

int Scene::AddMaterial(const Material& material) {
  materials_.push_back(material);
  return static_cast<int>(materials_.size()) - 1;
}

void Scene::AddBox(const OrientedBox& box, int material) {
  CHECK(material >= 0 && material < static_cast<int>(materials_.size()));
  Primitive p;
  p.shape = Shape::kBox;
  p.material = material;
  p.center = box.center;
  p.half_size = box.half_size;
  p.cos_yaw = std::cos(box.yaw);
  p.sin_yaw = std::sin(box.yaw);
  const double ex = std::abs(p.cos_yaw) * box.half_size.x() + std::abs(p.sin_yaw) * box.half_size.y();
  const double ey = std::abs(p.sin_yaw) * box.half_size.x() + std::abs(p.cos_yaw) * box.half_size.y();
  const Eigen::Vector3d extent(ex, ey, box.half_size.z());
  p.bounds = Eigen::AlignedBox3d(box.center - extent, box.center + extent);
  primitives_.push_back(p);
}

void Scene::AddCylinder(const Eigen::Vector2d& center_xy, double radius, double z0, double z1, int material) {
  CHECK(material >= 0 && material < static_cast<int>(materials_.size()));
  CHECK_LT(z0, z1);
  Primitive p;
  p.shape = Shape::kCylinder;
  p.material = material;
  p.center = Eigen::Vector3d(center_xy.x(), center_xy.y(), 0.5 * (z0 + z1));
  p.half_size = Eigen::Vector3d(radius, radius, 0.5 * (z1 - z0));
  p.bounds = Eigen::AlignedBox3d(p.center - p.half_size, p.center + p.half_size);
  primitives_.push_back(p);
}

void Scene::AddSphere(const Eigen::Vector3d& center, double radius, int material) {
  CHECK(material >= 0 && material < static_cast<int>(materials_.size()));
  Primitive p;
  p.shape = Shape::kSphere;
  p.material = material;
  p.center = center;
  p.half_size = Eigen::Vector3d::Constant(radius);
  p.bounds = Eigen::AlignedBox3d(center - p.half_size, center + p.half_size);
  primitives_.push_back(p);
}

void Scene::AddPlane(double z, bool facing_down, PlaneLayout layout) {
  planes_.push_back(Plane{z, facing_down, std::move(layout)});
}

void Scene::Build() {
  order_.resize(primitives_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  nodes_.clear();
  if (!primitives_.empty()) BuildNode(0, static_cast<int>(primitives_.size()));
}

int Scene::BuildNode(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d bounds, centroids;
  for (int i = first; i < first + count; ++i) {
    bounds.extend(primitives_[order_[i]].bounds);
    centroids.extend(primitives_[order_[i]].bounds.center());
  }
  nodes_[index].bounds = bounds;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Median split along the widest axis of the centroids.
  int axis = 0;
  centroids.sizes().maxCoeff(&axis);
  const int mid = first + count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count, [&](int a, int b) {
    return primitives_[a].bounds.center()[axis] < primitives_[b].bounds.center()[axis];
  });
  const int left = BuildNode(first, mid - first);
  const int right = BuildNode(mid, first + count - mid);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

bool Scene::IntersectPrimitive(const Primitive& p, const Ray& ray, double t_min, double t_max,
                               SurfaceHit* hit) const {
  switch (p.shape) {
    case Shape::kBox: {
      // Into the box frame (rotation by -yaw about z).
      const Eigen::Vector3d o = ray.origin - p.center;
      const Eigen::Vector3d lo(p.cos_yaw * o.x() + p.sin_yaw * o.y(), -p.sin_yaw * o.x() + p.cos_yaw * o.y(), o.z());
      const Eigen::Vector3d ld(p.cos_yaw * ray.direction.x() + p.sin_yaw * ray.direction.y(),
                               -p.sin_yaw * ray.direction.x() + p.cos_yaw * ray.direction.y(), ray.direction.z());
      double t_near = t_min, t_far = t_max;
      int near_axis = -1;
      for (int a = 0; a < 3; ++a) {
        if (ld[a] == 0.0) {
          if (std::abs(lo[a]) > p.half_size[a]) return false;
          continue;
        }
        double t0 = (-p.half_size[a] - lo[a]) / ld[a];
        double t1 = (p.half_size[a] - lo[a]) / ld[a];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_near) {
          t_near = t0;
          near_axis = a;
        }
        t_far = std::min(t_far, t1);
        if (t_near > t_far) return false;
      }
      if (near_axis < 0) return false;  // the origin is inside the box
      const Eigen::Vector3d local = lo + t_near * ld;
      Eigen::Vector3d local_normal = Eigen::Vector3d::Zero();
      local_normal[near_axis] = ld[near_axis] < 0.0 ? 1.0 : -1.0;
      hit->distance = t_near;
      hit->point = ray.origin + t_near * ray.direction;
      hit->normal = Eigen::Vector3d(p.cos_yaw * local_normal.x() - p.sin_yaw * local_normal.y(),
                                    p.sin_yaw * local_normal.x() + p.cos_yaw * local_normal.y(), local_normal.z());
      // Walls: u along the face, v = height in the world; roofs: the box's own x, y.
      if (near_axis == 0) {
        hit->uv = Eigen::Vector2d(local_normal.x() * local.y() + p.half_size.y(), hit->point.z());
      } else if (near_axis == 1) {
        hit->uv = Eigen::Vector2d(-local_normal.y() * local.x() + p.half_size.x(), hit->point.z());
      } else {
        hit->uv = Eigen::Vector2d(local.x() + p.half_size.x(), local.y() + p.half_size.y());
      }
      hit->material = p.material;
      return true;
    }
    case Shape::kCylinder: {
      const double r = p.half_size.x();
      const double z0 = p.center.z() - p.half_size.z(), z1 = p.center.z() + p.half_size.z();
      const Eigen::Vector2d o(ray.origin.x() - p.center.x(), ray.origin.y() - p.center.y());
      const Eigen::Vector2d d(ray.direction.x(), ray.direction.y());
      double best = kInf;
      bool side = false;
      const double a = d.squaredNorm();
      if (a > 0.0) {
        const double b = o.dot(d), c = o.squaredNorm() - r * r;
        const double disc = b * b - a * c;
        if (disc >= 0.0) {
          const double t = (-b - std::sqrt(disc)) / a;  // entry through the side
          const double z = ray.origin.z() + t * ray.direction.z();
          if (t > t_min && t <= t_max && z >= z0 && z <= z1) {
            best = t;
            side = true;
          }
        }
      }
      if (ray.direction.z() != 0.0) {  // caps
        for (double zc : {z0, z1}) {
          const double t = (zc - ray.origin.z()) / ray.direction.z();
          if (t > t_min && t <= t_max && t < best && (o + t * d).squaredNorm() <= r * r) {
            best = t;
            side = false;
          }
        }
      }
      if (best == kInf) return false;
      hit->distance = best;
      hit->point = ray.origin + best * ray.direction;
      const Eigen::Vector2d rel(hit->point.x() - p.center.x(), hit->point.y() - p.center.y());
      if (side) {
        hit->normal = Eigen::Vector3d(rel.x(), rel.y(), 0.0).normalized();
        hit->uv = Eigen::Vector2d(r * (std::atan2(rel.y(), rel.x()) + M_PI), hit->point.z());
      } else {
        hit->normal = Eigen::Vector3d(0.0, 0.0, ray.direction.z() < 0.0 ? 1.0 : -1.0);
        hit->uv = rel;
      }
      hit->material = p.material;
      return true;
    }
    case Shape::kSphere: {
      const double r = p.half_size.x();
      const Eigen::Vector3d o = ray.origin - p.center;
      const double b = o.dot(ray.direction), c = o.squaredNorm() - r * r;
      const double disc = b * b - c;
      if (disc < 0.0) return false;
      const double t = -b - std::sqrt(disc);
      if (t <= t_min || t > t_max) return false;
      hit->distance = t;
      hit->point = ray.origin + t * ray.direction;
      hit->normal = (hit->point - p.center) / r;
      const Eigen::Vector3d rel = hit->point - p.center;
      hit->uv = Eigen::Vector2d(r * (std::atan2(rel.y(), rel.x()) + M_PI), hit->point.z());
      hit->material = p.material;
      return true;
    }
  }
  return false;
}

bool Scene::Intersect(const Ray& ray, double max_distance, SurfaceHit* hit, double min_distance) const {
  double best = max_distance;
  bool found = false;
  SurfaceHit candidate;
  for (const Plane& plane : planes_) {
    const double dz = ray.direction.z();
    if (dz == 0.0) continue;
    // A ground is seen from above (ray going down), a ceiling from below.
    if (plane.facing_down ? dz < 0.0 : dz > 0.0) continue;
    const double t = (plane.z - ray.origin.z()) / dz;
    if (t <= min_distance || t > best) continue;
    const Eigen::Vector3d point = ray.origin + t * ray.direction;
    Eigen::Vector2d uv;
    const int material = plane.layout(point.head<2>(), &uv);
    if (material < 0) continue;
    best = t;
    found = true;
    hit->distance = t;
    hit->point = point;
    hit->normal = Eigen::Vector3d(0.0, 0.0, plane.facing_down ? -1.0 : 1.0);
    hit->uv = uv;
    hit->material = material;
  }
  if (nodes_.empty()) return found;
  const Eigen::Vector3d inv_dir = SafeInverse(ray.direction);
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const BvhNode& node = nodes_[stack[--top]];
    if (RayBoxEntry(node.bounds, ray.origin, inv_dir, min_distance, best) == kInf) continue;
    if (node.left < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        if (IntersectPrimitive(primitives_[order_[i]], ray, min_distance, best, &candidate)) {
          best = candidate.distance;
          *hit = candidate;
          found = true;
        }
      }
      continue;
    }
    // Visit the nearer child first.
    const double tl = RayBoxEntry(nodes_[node.left].bounds, ray.origin, inv_dir, min_distance, best);
    const double tr = RayBoxEntry(nodes_[node.right].bounds, ray.origin, inv_dir, min_distance, best);
    CHECK_LE(top + 2, 64);
    if (tl < tr) {
      if (tr != kInf) stack[top++] = node.right;
      if (tl != kInf) stack[top++] = node.left;
    } else {
      if (tl != kInf) stack[top++] = node.left;
      if (tr != kInf) stack[top++] = node.right;
    }
  }
  return found;
}

}  // namespace pdlvo::synthetic
