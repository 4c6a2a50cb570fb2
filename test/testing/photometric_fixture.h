#pragma once
// Small synthetic photometric observations for factor tests: smooth and
// bilinear images, a five-camera ring, observations that land inside the
// target image at a given motion.
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <random>
#include <utility>

#include "factors/photometric_observation.h"
#include "geometry/se3.h"
#include "image/image.h"
#include "testing/random_pose.h"

namespace pdlvo {
namespace testing {

constexpr int kWidth = 160, kHeight = 120;

// A smooth image, so that interpolation kinks barely matter to numeric checks.
inline ImageF SmoothImage(double phase) {
  ImageF img(kHeight, kWidth);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
      img(v, u) = static_cast<float>(128.0 + 60.0 * std::sin(0.09 * u + phase) * std::cos(0.07 * v - phase) +
                                     20.0 * std::sin(0.031 * (u + v)));
  return img;
}

inline PinholeCamera Camera() { return PinholeCamera{kWidth, kHeight, 110.0, 108.0, 79.5, 59.5}; }

// Camera i looks along the body direction at yaw 72 i degrees (body x forward,
// z up; camera z forward, x right, y down).
inline Eigen::Isometry3d CameraFromBody(int i) {
  Eigen::Matrix3d R_body_cam;
  R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d yaw = SO3Exp(Eigen::Vector3d(0, 0, i * 72.0 * M_PI / 180.0));
  return MakeIsometry(yaw * R_body_cam, Eigen::Vector3d(0.1 * std::cos(i * 1.25), 0.1 * std::sin(i * 1.25), 0.02 * i))
      .inverse();
}

// A bilinear function of (u, v): its interpolant has no kinks, so numeric
// differences of it are exact up to rounding.
inline ImageF BilinearImage() {
  ImageF img(kHeight, kWidth);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) img(v, u) = static_cast<float>(50.0 + 0.8 * u + 0.5 * v + 0.004 * u * v);
  return img;
}

struct TestScene {
  explicit TestScene(ImageF img = SmoothImage(0.4)) : image(std::move(img)), sampler(image) {}
  ImageF image;
  ImageSampler sampler;
};

// An observation of a point that lands inside the target image at pose
// T_bf_bk: sampled from the target side, so cross-camera pairs work too. Its
// pattern pixels carry weights in [0.2, 1], as the gradient weight gives.
template <int N>
PhotometricObservation<N> RandomObservation(std::mt19937& rng, const TestScene& scene, int host_cam, int target_cam,
                                            const Eigen::Isometry3d& T_bf_bk,
                                            const Pattern<N>& pattern) {
  std::uniform_real_distribution<double> U(15, kWidth - 16), V(15, kHeight - 16), D(2.0, 20.0), I(0, 255),
      A(0.8, 1.2), B(-10, 10), W(0.2, 1.0);
  PhotometricObservation<N> obs;
  obs.host_camera = Camera();
  obs.target_camera = Camera();
  obs.T_hostcam_body = CameraFromBody(host_cam);
  obs.T_targetcam_body = CameraFromBody(target_cam);
  obs.target_image = &scene.sampler;
  obs.offsets = pattern;
  obs.a = A(rng);
  obs.b = B(rng);
  for (int m = 0; m < N; ++m) obs.host_intensities[m] = I(rng);
  for (int m = 0; m < N; ++m) obs.weights[m] = W(rng);
  for (;;) {
    const Eigen::Vector3d p_cl = obs.target_camera.Unproject(Eigen::Vector2d(U(rng), V(rng)), D(rng));
    const Eigen::Vector3d p_bk = T_bf_bk.inverse() * (obs.T_targetcam_body.inverse() * p_cl);
    const Eigen::Vector3d p_cj = obs.T_hostcam_body * p_bk;
    if (p_cj.z() < 0.5) continue;  // behind the host camera: try another point
    obs.host_pixel = obs.host_camera.Project(p_cj);
    obs.host_depth = p_cj.z();
    return obs;
  }
}

inline Eigen::Isometry3d RandomMotion(std::mt19937& rng) {
  return MakeIsometry(SO3ExpQuaternion(RandomVector3(rng, 0.15)), RandomVector3(rng, 0.3));
}

}  // namespace testing
}  // namespace pdlvo
