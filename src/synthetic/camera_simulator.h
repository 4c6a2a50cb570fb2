#pragma once
// Images of the synthetic world: exact ray casting through each pixel, with
// supersampling, a sun + ambient light model, and a sensor model (auto
// exposure with per-camera dynamics, vignetting, shot and read noise, gamma,
// 8-bit quantisation with saturation, motion blur over the exposure time).
#include <functional>
#include <random>
#include <vector>

#include "camera/pinhole_camera.h"
#include "geometry/se3.h"
#include "image/image.h"
#include "synthetic/scene.h"

namespace pdlvo::synthetic {

struct LightOptions {
  Eigen::Vector3d sun_direction = Eigen::Vector3d(0.3, 0.5, 0.8).normalized();  // towards the sun, scene frame
  double sun = 1.0;      // radiance scale of direct sunlight
  double ambient = 0.4;  // sky and bounce light
  double sky = 1.4;      // radiance of the sky at the horizon
};

struct RenderOptions {
  int supersampling = 2;  // n x n rays per pixel
  int num_threads = 2;
  LightOptions light;
};

// Linear radiance per pixel (float, arbitrary units) and, when depth is not
// null, the z depth of the surface seen through the pixel centre (0 = sky).
void RenderRadiance(const Scene& scene, const PinholeCamera& camera, const Eigen::Isometry3d& T_scene_cam,
                    const RenderOptions& options, ImageF* radiance, ImageF* depth);

struct SensorOptions {
  double target_brightness = 0.4;  // auto exposure aims the mean linear value here (0..1)
  double ae_rate = 0.35;           // fraction of the log-exposure error corrected per frame
  double ae_spread = 0.15;         // per-camera spread of the target (relative)
  double vignetting = 0.25;        // relative falloff at the image corners
  double gamma = 2.2;
  double read_noise_dn = 1.0;      // sigma, in 8-bit numbers of the linear signal
  double shot_noise = 0.4;         // sigma = shot_noise * sqrt(signal in DN)
};

// Per-camera auto exposure and the rest of the sensor chain. One instance per
// camera; the state (current exposure) carries from frame to frame.
class CameraSensor {
 public:
  CameraSensor(const SensorOptions& options, int camera_index, unsigned seed);

  // Turns radiance into an 8-bit-valued float image. exposure_factor scales
  // the auto exposure's choice (effects: > 1 over-exposes, < 1 under-exposes,
  // 0 blacks out); the auto exposure then adapts to what it measured.
  ImageF Expose(const ImageF& radiance, double exposure_factor, std::mt19937_64& rng);

  double exposure() const { return exposure_; }

 private:
  SensorOptions options_;
  double target_;
  double rate_;
  double exposure_ = -1.0;  // < 0: not yet initialised
};

}  // namespace pdlvo::synthetic
