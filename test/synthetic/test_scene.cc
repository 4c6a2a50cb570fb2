#include "synthetic/scene.h"

#include <gtest/gtest.h>

#include <random>

namespace pdlvo::synthetic {
namespace {

Ray MakeRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& towards) {
  return Ray{origin, (towards - origin).normalized()};
}

TEST(Scene, BoxHitDistanceNormalAndWallCoordinates) {
  Scene scene;
  const int m = scene.AddMaterial(Material{});
  scene.AddBox(OrientedBox{Eigen::Vector3d(10, 0, 2), Eigen::Vector3d(1, 3, 2), 0.0}, m);
  scene.Build();
  SurfaceHit hit;
  ASSERT_TRUE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 0.5, 1.5), Eigen::Vector3d(10, 0.5, 1.5)), 100, &hit));
  EXPECT_NEAR(hit.distance, 9.0, 1e-12);
  EXPECT_LT((hit.normal - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(hit.uv.y(), 1.5, 1e-12);  // v is the height
  EXPECT_EQ(hit.material, m);
  EXPECT_FALSE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 0.5, 1.5), Eigen::Vector3d(10, 0.5, 1.5)), 8.5, &hit));
  EXPECT_FALSE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 5, 1.5), Eigen::Vector3d(10, 5, 1.5)), 100, &hit));
}

TEST(Scene, RotatedBox) {
  Scene scene;
  const int m = scene.AddMaterial(Material{});
  // A 2 x 2 box rotated by 45 degrees: its corner points at the origin, at x = 10 - sqrt(2).
  scene.AddBox(OrientedBox{Eigen::Vector3d(10, 0, 1), Eigen::Vector3d(1, 1, 1), M_PI / 4}, m);
  scene.Build();
  SurfaceHit hit;
  ASSERT_TRUE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 0.3, 1), Eigen::Vector3d(1, 0.3, 1)), 100, &hit));
  EXPECT_NEAR(hit.distance, 10 - std::sqrt(2.0) + 0.3, 1e-9);  // the face x - y = 10 - sqrt(2)
  EXPECT_LT((hit.normal - Eigen::Vector3d(-1, 1, 0).normalized()).norm(), 1e-9);
}

TEST(Scene, CylinderSphereAndPlanes) {
  Scene scene;
  const int m = scene.AddMaterial(Material{});
  const int ground = scene.AddMaterial(Material{TextureKind::kAsphalt});
  scene.AddCylinder(Eigen::Vector2d(5, 0), 0.5, 0.0, 4.0, m);
  scene.AddSphere(Eigen::Vector3d(-5, 0, 2), 1.0, m);
  scene.AddPlane(0.0, false, [ground](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
    *uv = xy;
    return xy.norm() < 50 ? ground : -1;
  });
  scene.AddPlane(3.0, true, [m](const Eigen::Vector2d& xy, Eigen::Vector2d* uv) {
    *uv = xy;
    return xy.x() > 20 ? m : -1;
  });
  scene.Build();
  SurfaceHit hit;
  ASSERT_TRUE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1)), 100, &hit));
  EXPECT_NEAR(hit.distance, 4.5, 1e-12);
  EXPECT_LT((hit.normal - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  ASSERT_TRUE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(-1, 0, 2)), 100, &hit));
  EXPECT_NEAR(hit.distance, 4.0, 1e-12);
  // Ground, seen from above; the hole of the layout lets the ray through.
  ASSERT_TRUE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 2, 1), Eigen::Vector3d(0, 3, 0)), 100, &hit));
  EXPECT_EQ(hit.material, ground);
  EXPECT_NEAR(hit.point.z(), 0.0, 1e-12);
  EXPECT_NEAR(hit.uv.y(), 3.0, 1e-12);
  EXPECT_FALSE(scene.Intersect(MakeRay(Eigen::Vector3d(0, 60, 1), Eigen::Vector3d(0, 61, 0)), 100, &hit));
  // Ceiling only from below and only where its layout says.
  ASSERT_TRUE(scene.Intersect(MakeRay(Eigen::Vector3d(25, 0, 1), Eigen::Vector3d(25, 0.1, 2)), 100, &hit));
  EXPECT_NEAR(hit.point.z(), 3.0, 1e-12);
  EXPECT_LT((hit.normal - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_FALSE(scene.Intersect(MakeRay(Eigen::Vector3d(15, 0, 1), Eigen::Vector3d(15, 0.1, 2)), 100, &hit));
}

TEST(Scene, BvhFindsTheSameNearestHitAsBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-40, 40), size(0.2, 4), angle(-M_PI, M_PI), unit(-1, 1);
  Scene full;
  std::vector<Scene> singles(300);
  const Material material{};
  full.AddMaterial(material);
  for (int i = 0; i < 300; ++i) {
    singles[i].AddMaterial(material);
    const int kind = i % 3;
    if (kind == 0) {
      const OrientedBox box{Eigen::Vector3d(pos(rng), pos(rng), size(rng)),
                            Eigen::Vector3d(size(rng), size(rng), size(rng)), angle(rng)};
      full.AddBox(box, 0);
      singles[i].AddBox(box, 0);
    } else if (kind == 1) {
      const Eigen::Vector2d c(pos(rng), pos(rng));
      const double r = 0.5 * size(rng), z1 = 2 * size(rng);
      full.AddCylinder(c, r, 0.0, z1, 0);
      singles[i].AddCylinder(c, r, 0.0, z1, 0);
    } else {
      const Eigen::Vector3d c(pos(rng), pos(rng), size(rng));
      const double r = 0.5 * size(rng);
      full.AddSphere(c, r, 0);
      singles[i].AddSphere(c, r, 0);
    }
    singles[i].Build();
  }
  full.Build();
  int hits = 0;
  for (int k = 0; k < 500; ++k) {
    const Ray ray{Eigen::Vector3d(pos(rng), pos(rng), 1.0 + size(rng)),
                  Eigen::Vector3d(unit(rng), unit(rng), 0.2 * unit(rng)).normalized()};
    SurfaceHit hit, single_hit;
    double best = 1e9;
    for (const Scene& s : singles) {
      if (s.Intersect(ray, 200, &single_hit)) best = std::min(best, single_hit.distance);
    }
    const bool found = full.Intersect(ray, 200, &hit);
    EXPECT_EQ(found, best < 1e9);
    if (found) {
      EXPECT_NEAR(hit.distance, best, 1e-9);
      ++hits;
    }
  }
  EXPECT_GT(hits, 100);
}

}  // namespace
}  // namespace pdlvo::synthetic
