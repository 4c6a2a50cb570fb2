#pragma once
// The fixed data of one photometric residual block and the residual itself
// (docs/design.md 4.1), shared by the automatic and the analytic cost functions.
//
// A point of host camera j (pixel u at level 0, LiDAR depth d) is
//   p_cj = d K_j^-1 [u; 1],   p_bk = T_b_cj p_cj   (in the host body frame),
// a body pose moves it to the target body frame, p_bf = T_bf_bk p_bk, and
//   p_cl = T_cl_b p_bf,  u' = pi_l(p_cl),
//   r_m = w_m (I_l(u' + o_m) - (a I_j(u + o_m) + b)),   m = 1..N,
// with o_m the pattern offsets in pixels of the pyramid level in use (the
// pattern is applied around the projected centre, as DSO does) and w_m a
// fixed weight per pattern pixel (GradientWeight: DSO's down-weighting of
// pixels on strong host gradients, where a small misalignment or blur moves
// the intensity most; 1 by default). Where the host and target views differ
// much (another camera of the rig), the pattern can be warped: o_m in the
// target becomes A o_m, A = d u' / d u the local map of the host image into
// the target image of a patch at the host depth (PatternWarp), fixed while
// the problem is solved.
//
// Leaving the image must not lower the cost: when p_cl is behind the camera
// (z < kMinDepth), or any pattern pixel falls outside the target image or its
// mask, residual m is OutsideResidual(m), with zero derivative. By default it
// is w_m max(|a h_m + b|, |255 - a h_m - b|), the largest |r_m| any target
// intensity I in [0, 255] can give, so no in-image residual costs more. A
// problem may instead freeze the block's residuals at the start of a solve
// (SetOutsideResiduals): leaving then neither lowers the cost below where the
// block started nor blocks every step that pushes a point over an image edge
// with a huge jump. The problems drop such blocks at the next
// re-linearisation.
#include <ceres/jet.h>
#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <opencv2/core.hpp>

#include "camera/pinhole_camera.h"
#include "geometry/se3.h"
#include "image/image_sampler.h"

namespace pdlvo {

constexpr double kMaxIntensity = 255.0;
constexpr double kMinDepth = 1e-3;  // metres

// A residual pattern: N offsets in whole pixels of the level in use, so that
// all its samples share one pair of bilinear weights (unless it is warped).
template <int N>
using Pattern = std::array<Eigen::Vector2i, N>;

// DSO's 8-pixel residual pattern, and the single pixel.
inline Pattern<8> DsoPattern8() {
  return {Eigen::Vector2i(0, -2), Eigen::Vector2i(-1, -1), Eigen::Vector2i(1, -1), Eigen::Vector2i(-2, 0),
          Eigen::Vector2i(0, 0),  Eigen::Vector2i(2, 0),   Eigen::Vector2i(-1, 1), Eigen::Vector2i(0, 2)};
}
inline Pattern<1> SinglePixelPattern() { return {Eigen::Vector2i(0, 0)}; }

// True if the four pixels bilinear interpolation at (u, v) reads (the
// ImageSampler's, (u, v) inside the image) are all valid in `mask`.
inline bool BilinearTapsValid(const cv::Mat1b& mask, double u, double v) {
  const int x0 = std::min(static_cast<int>(u), mask.cols - 2);
  const int y0 = std::min(static_cast<int>(v), mask.rows - 2);
  const uint8_t* r0 = mask.ptr<uint8_t>(y0);
  const uint8_t* r1 = mask.ptr<uint8_t>(y0 + 1);
  return r0[x0] && r0[x0 + 1] && r1[x0] && r1[x0 + 1];
}

namespace internal {
inline double Scalar(double x) { return x; }
template <int M>
double Scalar(const ceres::Jet<double, M>& x) {
  return x.a;
}
}  // namespace internal

template <int N>
struct PhotometricObservation {
  // Host side.
  Eigen::Vector2d host_pixel = Eigen::Vector2d::Zero();  // level 0
  double host_depth = 1.0;                               // z in the host camera, metres
  Eigen::Isometry3d T_hostcam_body = Eigen::Isometry3d::Identity();
  std::array<double, N> host_intensities{};  // I_j(u + o_m) at the level in use
  PinholeCamera host_camera;                 // level 0 intrinsics of camera j

  // Target side, at the level in use.
  Eigen::Isometry3d T_targetcam_body = Eigen::Isometry3d::Identity();
  PinholeCamera target_camera;
  const ImageSampler* target_image = nullptr;  // must outlive the cost function
  const cv::Mat1b* target_mask = nullptr;      // optional, same size as the image

  Pattern<N> offsets{};
  // With `warped`, the pattern's pixels in the target are target_offsets
  // (A o_m); otherwise o_m.
  Eigen::Matrix<double, 2, N> target_offsets = Eigen::Matrix<double, 2, N>::Zero();
  bool warped = false;
  double a = 1.0, b = 0.0;  // brightness: target ~ a * host + b
  std::array<double, N> weights = UnitWeights();  // w_m, positive
  std::array<double, N> frozen_outside{};
  bool has_frozen_outside = false;

  static std::array<double, N> UnitWeights() {
    std::array<double, N> w;
    w.fill(1.0);
    return w;
  }

  // The point in the host body frame, p_bk = T_hostcam_body^-1 p_cj (the
  // rigid inverse applied as R^T (p - t), without forming it).
  Eigen::Vector3d HostPointInBody() const {
    return T_hostcam_body.linear().transpose() *
           (host_camera.Unproject(host_pixel, host_depth) - T_hostcam_body.translation());
  }

  Eigen::Vector2d TargetOffset(int m) const {
    if (warped) return target_offsets.col(m);
    return offsets[m].template cast<double>();
  }

  void WarpPattern(const Eigen::Matrix2d& A) {
    for (int m = 0; m < N; ++m) target_offsets.col(m) = A * offsets[m].template cast<double>();
    warped = true;
  }

  // The residual of pattern pixel m when the point is outside (see above),
  // weighted like the others.
  double OutsideResidual(int m) const {
    if (has_frozen_outside) return frozen_outside[m];
    const double predicted = a * host_intensities[m] + b;
    return weights[m] * std::max(std::abs(predicted), std::abs(kMaxIntensity - predicted));
  }

  void SetOutsideResiduals(const std::array<double, N>& residuals) {
    frozen_outside = residuals;
    has_frozen_outside = true;
  }

  // True if every pattern pixel around the projection (u, v) lies inside the
  // target image and all four pixels its interpolation reads are valid in the
  // mask.
  bool PatternUsable(double u, double v) const {
    for (int m = 0; m < N; ++m) {
      const Eigen::Vector2d o = TargetOffset(m);
      const double pu = u + o.x(), pv = v + o.y();
      if (!target_image->InBounds(pu, pv)) return false;
      if (target_mask != nullptr && !BilinearTapsValid(*target_mask, pu, pv)) return false;
    }
    return true;
  }

  // The target image and its derivatives at the pattern pixels around the
  // projection uv; false if the pattern is not usable there.
  bool SamplePattern(const Eigen::Vector2d& uv, double* values, double* du, double* dv) const {
    // Away from the image borders and without a mask, one check per sample
    // suffices (the same values as below).
    if (target_mask == nullptr) {
      if (warped ? target_image->EvaluateOffsets(uv.x(), uv.y(), target_offsets, values, du, dv)
                 : target_image->EvaluateShifted(uv.x(), uv.y(), offsets, values, du, dv))
        return true;
    }
    if (!PatternUsable(uv.x(), uv.y())) return false;
    for (int m = 0; m < N; ++m) {
      const Eigen::Vector2d o = TargetOffset(m);
      target_image->Evaluate(uv.x() + o.x(), uv.y() + o.y(), &values[m], &du[m], &dv[m]);
    }
    return true;
  }

  // Programmer errors: a missing image, or a mask of another size.
  void CheckTarget() const {
    CHECK(target_image != nullptr) << "photometric observation without a target image";
    if (target_mask != nullptr) {
      CHECK(target_mask->cols == target_image->width() && target_mask->rows == target_image->height())
          << "target mask and image sizes differ";
    }
  }

  // Residuals of a point given in the target body frame. Returns false if the
  // point is outside (residuals then hold OutsideResidual(m)).
  template <typename T>
  bool Residuals(const Eigen::Matrix<T, 3, 1>& p_bf, T* residuals) const {
    if constexpr (std::is_same_v<T, double>) {
      return ResidualsAndJacobian(p_bf, residuals, nullptr, nullptr);
    } else {
      const Eigen::Matrix<T, 3, 1> p_cl = T_targetcam_body.linear().cast<T>() * p_bf +
                                          T_targetcam_body.translation().cast<T>();
      bool inside = internal::Scalar(p_cl.z()) >= kMinDepth;
      Eigen::Matrix<T, 2, 1> uv;
      if (inside) {
        uv = target_camera.Project(p_cl);
        inside = PatternUsable(internal::Scalar(uv.x()), internal::Scalar(uv.y()));
      }
      if (!inside) {
        for (int m = 0; m < N; ++m) residuals[m] = T(OutsideResidual(m));
        return false;
      }
      for (int m = 0; m < N; ++m) {
        const Eigen::Vector2d o = TargetOffset(m);
        const T sample = (*target_image)(uv.x() + T(o.x()), uv.y() + T(o.y()));
        residuals[m] = T(weights[m]) * (sample - T(a * host_intensities[m] + b));
      }
      return true;
    }
  }

  // The same residuals with their analytic derivative, through the same
  // interpolant, factored as d r / d p_bf = G * B: G (N x 2) holds the image
  // gradients at the pattern pixels, B (2 x 3) = d u' / d p_bf. Keeping the
  // factors apart lets callers multiply the thin B by the pose Jacobians
  // first. Outside, G is zero.
  bool ResidualsAndJacobian(const Eigen::Vector3d& p_bf, double* residuals, Eigen::Matrix<double, N, 2>* G,
                            Eigen::Matrix<double, 2, 3>* B) const {
    const Eigen::Matrix3d& R_cl_b = T_targetcam_body.linear();
    const Eigen::Vector3d p_cl = R_cl_b * p_bf + T_targetcam_body.translation();
    Eigen::Matrix<double, 2, 3> P;
    const bool inside = ResidualsInCamera(p_cl, residuals, G, B != nullptr ? &P : nullptr);
    if (B != nullptr) *B = inside ? Eigen::Matrix<double, 2, 3>(P * R_cl_b) : Eigen::Matrix<double, 2, 3>::Zero();
    return inside;
  }

  // The same at the point p_cl given in the target camera, with P = d u' /
  // d p_cl (the projection's Jacobian) in place of B. Outside, G and P are zero.
  bool ResidualsInCamera(const Eigen::Vector3d& p_cl, double* residuals, Eigen::Matrix<double, N, 2>* G,
                         Eigen::Matrix<double, 2, 3>* P) const {
    bool inside = p_cl.z() >= kMinDepth;
    double values[N], du[N], dv[N];
    if (inside) {
      const Eigen::Vector2d uv = target_camera.Project(p_cl);
      inside = SamplePattern(uv, values, du, dv);
    }
    if (!inside) {
      for (int m = 0; m < N; ++m) residuals[m] = OutsideResidual(m);
      if (G != nullptr) G->setZero();
      if (P != nullptr) P->setZero();
      return false;
    }
    for (int m = 0; m < N; ++m) residuals[m] = weights[m] * (values[m] - (a * host_intensities[m] + b));
    if (G != nullptr) {
      for (int m = 0; m < N; ++m) {
        (*G)(m, 0) = weights[m] * du[m];
        (*G)(m, 1) = weights[m] * dv[m];
      }
    }
    if (P != nullptr) *P = target_camera.ProjectJacobian(p_cl);
    return true;
  }

  // Prefetches the target pixels the pattern will read for the point p_bf
  // (ImageSampler::Prefetch; a warped pattern may reach a pixel further).
  void PrefetchTarget(const Eigen::Vector3d& p_bf) const {
    PrefetchInCamera(T_targetcam_body.linear() * p_bf + T_targetcam_body.translation());
  }

  // The same for the point p_cl given in the target camera.
  void PrefetchInCamera(const Eigen::Vector3d& p_cl) const {
    if (p_cl.z() < kMinDepth) return;
    const Eigen::Vector2d uv = target_camera.Project(p_cl);
    target_image->Prefetch(uv.x(), uv.y(), warped ? 3 : 2);
  }

  // B = d u' / d p_bf of the target projection at p_bf (no image involved).
  Eigen::Matrix<double, 2, 3> ProjectionJacobian(const Eigen::Vector3d& p_bf) const {
    const Eigen::Matrix3d& R_cl_b = T_targetcam_body.linear();
    return target_camera.ProjectJacobian(R_cl_b * p_bf + T_targetcam_body.translation()) * R_cl_b;
  }
};

// DSO's gradient-dependent weight of a pattern pixel whose host image
// gradient is g, as the factor on its residual: sqrt(c^2 / (c^2 + |g|^2)),
// so that its squared residual is weighted by c^2 / (c^2 + |g|^2). c <= 0:
// unweighted (1).
inline double GradientWeight(double c, double du, double dv) {
  if (c <= 0.0) return 1.0;
  return std::sqrt(c * c / (c * c + du * du + dv * dv));
}

// The local map A = d u' / d u of host pixels into the target image, for a
// patch at constant host depth (p_c = depth K^-1 [u; 1]): A = d pi(p_t) / d p_t
// R_target_host [depth / fx, 0; 0, depth / fy; 0, 0], with the host intrinsics
// and the target point p_t (in the target camera) at the level in use.
inline Eigen::Matrix2d PatternWarp(const PinholeCamera& host_at_level, double host_depth,
                                   const Eigen::Matrix3d& R_targetcam_hostcam, const PinholeCamera& target_at_level,
                                   const Eigen::Vector3d& p_targetcam) {
  Eigen::Matrix<double, 3, 2> dp_du = Eigen::Matrix<double, 3, 2>::Zero();
  dp_du(0, 0) = host_depth / host_at_level.fx;
  dp_du(1, 1) = host_depth / host_at_level.fy;
  return target_at_level.ProjectJacobian(p_targetcam) * R_targetcam_hostcam * dp_du;
}

}  // namespace pdlvo
