#include "synthetic/camera_simulator.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "synthetic/texture.h"

namespace pdlvo::synthetic {
namespace {

constexpr double kMaxDistance = 1000.0;

double SkyRadiance(const LightOptions& light, const Eigen::Vector3d& direction) {
  const double elevation = std::max(0.0, direction.z());
  const double sun_glow = std::pow(std::max(0.0, direction.dot(light.sun_direction)), 64.0);
  return light.sky * (1.0 + 0.5 * elevation) + 2.0 * light.sun * sun_glow;
}

double SurfaceRadiance(const Scene& scene, const LightOptions& light, const Ray& ray, const SurfaceHit& hit,
                       double pixel_angle) {
  const Material& m = scene.material(hit.material);
  const double cos_view = std::abs(hit.normal.dot(ray.direction));
  const double footprint = hit.distance * pixel_angle / std::max(cos_view, 0.2);
  const double albedo = Albedo(m, hit.uv, footprint);
  const double sun = std::max(0.0, hit.normal.dot(light.sun_direction));
  double radiance = albedo * (light.ambient + light.sun * sun);
  if (m.specular > 0.0f) {
    const Eigen::Vector3d reflected = ray.direction - 2.0 * ray.direction.dot(hit.normal) * hit.normal;
    const double r = std::max(0.0, reflected.dot(light.sun_direction));
    const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4, r16 = r8 * r8;
    radiance += m.specular * (light.sun + light.ambient) * 3.0 * r16 * r16;  // Phong, exponent 32
  }
  return radiance + m.emission;
}

}  // namespace

void RenderRadiance(const Scene& scene, const PinholeCamera& camera, const Eigen::Isometry3d& T_scene_cam,
                    const RenderOptions& options, ImageF* radiance, ImageF* depth) {
  CHECK_GE(options.supersampling, 1);
  radiance->create(camera.height, camera.width);
  if (depth != nullptr) depth->create(camera.height, camera.width);
  const int n = options.supersampling;
  const double pixel_angle = 1.0 / (std::max(camera.fx, camera.fy) * n);
  const Eigen::Matrix3d R = T_scene_cam.linear();
  const Eigen::Vector3d origin = T_scene_cam.translation();
  // Rows are interleaved between threads: sky at the top and ground at the
  // bottom cost very differently.
  const int threads = std::max(1, std::min(options.num_threads, camera.height));
  auto render_rows = [&](int first_row) {
    SurfaceHit hit;
    for (int y = first_row; y < camera.height; y += threads) {
      float* out = radiance->ptr<float>(y);
      float* out_depth = depth != nullptr ? depth->ptr<float>(y) : nullptr;
      for (int x = 0; x < camera.width; ++x) {
        double sum = 0.0;
        for (int sy = 0; sy < n; ++sy) {
          for (int sx = 0; sx < n; ++sx) {
            // Sub-pixel sample positions on a regular grid inside the pixel.
            const double u = x + (sx + 0.5) / n - 0.5, v = y + (sy + 0.5) / n - 0.5;
            const Eigen::Vector3d d_cam((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
            const Ray ray{origin, (R * d_cam).normalized()};
            sum += scene.Intersect(ray, kMaxDistance, &hit) ? SurfaceRadiance(scene, options.light, ray, hit, pixel_angle)
                                                             : SkyRadiance(options.light, ray.direction);
          }
        }
        out[x] = static_cast<float>(sum / (n * n));
        if (out_depth != nullptr) {
          const Eigen::Vector3d d_cam((x - camera.cx) / camera.fx, (y - camera.cy) / camera.fy, 1.0);
          const Ray ray{origin, (R * d_cam).normalized()};
          // z depth = distance along the ray * cos of its angle to the axis.
          out_depth[x] = scene.Intersect(ray, kMaxDistance, &hit) ? static_cast<float>(hit.distance / d_cam.norm()) : 0.0f;
        }
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(render_rows, t);
  render_rows(0);
  for (std::thread& w : workers) w.join();
}

CameraSensor::CameraSensor(const SensorOptions& options, int camera_index, unsigned seed) : options_(options) {
  // Each camera gets its own target brightness and adaptation speed.
  std::mt19937 rng(seed * 7919u + static_cast<unsigned>(camera_index) * 104729u + 17u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  target_ = options.target_brightness * (1.0 + options.ae_spread * u(rng));
  rate_ = std::clamp(options.ae_rate * (1.0 + 0.5 * u(rng)), 0.0, 1.0);
}

ImageF CameraSensor::Expose(const ImageF& radiance, double exposure_factor, std::mt19937_64& rng) {
  const int w = radiance.cols, h = radiance.rows;
  const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1);
  const double corner2 = cx * cx + cy * cy;
  ImageF vignetted(h, w);
  double sum = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / corner2;
      const float value = static_cast<float>(radiance(y, x) * (1.0 - options_.vignetting * r2));
      vignetted(y, x) = value;
      sum += value;
    }
  }
  const double mean = std::max(sum / (static_cast<double>(w) * h), 1e-6);
  const double wanted = target_ / mean;
  if (exposure_ < 0.0) {
    exposure_ = wanted;  // converged on the first frame
  } else {
    exposure_ *= std::exp(rate_ * (std::log(wanted) - std::log(exposure_)));
  }
  const double gain = exposure_ * exposure_factor;
  std::normal_distribution<double> normal(0.0, 1.0);
  ImageF out(h, w);
  const double inv_gamma = 1.0 / options_.gamma;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double signal = 255.0 * std::min(vignetted(y, x) * gain, 1.5);  // linear, in DN
      const double sigma = std::sqrt(options_.read_noise_dn * options_.read_noise_dn +
                                     options_.shot_noise * options_.shot_noise * signal);
      const double linear = std::clamp((signal + sigma * normal(rng)) / 255.0, 0.0, 1.0);
      out(y, x) = static_cast<float>(std::round(255.0 * std::pow(linear, inv_gamma)));
    }
  }
  return out;
}

}  // namespace pdlvo::synthetic
