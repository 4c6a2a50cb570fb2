#pragma once
// Photometric cost functions (DESIGN.md 4.1), parameterised only by body poses
// stored as [tx ty tz qx qy qz qw] on the PoseManifold.
//
// Tracking: one block x = T_cur_kf;  p_bf = x * p_bk.
// BA: two blocks, host x_k = T_w_bk and target x_f = T_w_bf;
//     p_bf = x_f^-1 * x_k * p_bk.
// Host and target cameras are data of the observation, so same-camera and
// cross-camera pairs go through the same code.
//
// Each exists as an automatic-differentiation reference and as an analytic
// SizedCostFunction. The analytic Jacobians are computed in the tangent space
// of the right perturbation x * Exp(delta), delta = [rho; phi]:
//   tracking:     d p_bf / d delta   = [R, -R [p_bk]x]                 (R of x)
//   BA, host:     d p_bf / d delta_k = R_f^T R_k [I, -[p_bk]x]
//   BA, target:   d p_bf / d delta_f = [-I, [p_bf]x]
// and lifted to the 7 ambient columns with J_ambient = J_tangent * MinusJacobian(x),
// so that Ceres' J_ambient * PlusJacobian(x) gives J_tangent back.
#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <memory>

#include "core/pose_manifold.h"
#include "factors/photometric_observation.h"

namespace pdlvo {

template <int N>
class PhotometricTrackingFactor final : public ceres::SizedCostFunction<N, 7> {
 public:
  explicit PhotometricTrackingFactor(const PhotometricObservation<N>& observation)
      : obs_(observation), p_bk_(observation.HostPointInBody()) {
    obs_.CheckTarget();
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* x = parameters[0];
    const Eigen::Map<const Eigen::Vector3d> t(x);
    const Eigen::Map<const Eigen::Quaterniond> q(x + 3);
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d p_bf = R * p_bk_ + t;
    if (jacobians == nullptr || jacobians[0] == nullptr) {
      obs_.ResidualsAndJacobian(p_bf, residuals, nullptr, nullptr);
      return true;
    }
    Eigen::Matrix<double, N, 2> G;
    Eigen::Matrix<double, 2, 3> B;
    Eigen::Map<Eigen::Matrix<double, N, 7, Eigen::RowMajor>> J(jacobians[0]);
    if (!obs_.ResidualsAndJacobian(p_bf, residuals, &G, &B)) {
      J.setZero();
      return true;
    }
    // d u' / d delta (2 x 6), lifted to 2 x 7, then the N x 2 gradients.
    Eigen::Matrix<double, 2, 6> du;
    du.leftCols<3>() = B * R;
    du.rightCols<3>() = -du.leftCols<3>() * Hat(p_bk_);
    J.noalias() = G * PoseManifold::Lift<2>(du, R, q);
    return true;
  }

  const PhotometricObservation<N>& observation() const { return obs_; }

 private:
  PhotometricObservation<N> obs_;
  Eigen::Vector3d p_bk_;
};

template <int N>
class PhotometricBAFactor final : public ceres::SizedCostFunction<N, 7, 7> {
 public:
  explicit PhotometricBAFactor(const PhotometricObservation<N>& observation)
      : obs_(observation), p_bk_(observation.HostPointInBody()) {
    obs_.CheckTarget();
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* xk = parameters[0];
    const double* xf = parameters[1];
    const Eigen::Map<const Eigen::Quaterniond> qk(xk + 3), qf(xf + 3);
    const Eigen::Matrix3d Rk = qk.toRotationMatrix();
    const Eigen::Matrix3d Rf = qf.toRotationMatrix();
    const Eigen::Vector3d p_w = Rk * p_bk_ + Eigen::Map<const Eigen::Vector3d>(xk);
    const Eigen::Vector3d p_bf = Rf.transpose() * (p_w - Eigen::Map<const Eigen::Vector3d>(xf));
    const bool want_host = jacobians != nullptr && jacobians[0] != nullptr;
    const bool want_target = jacobians != nullptr && jacobians[1] != nullptr;
    if (!want_host && !want_target) {
      obs_.ResidualsAndJacobian(p_bf, residuals, nullptr, nullptr);
      return true;
    }
    Eigen::Matrix<double, N, 2> G;
    Eigen::Matrix<double, 2, 3> B;
    const bool inside = obs_.ResidualsAndJacobian(p_bf, residuals, &G, &B);
    if (want_host) {
      Eigen::Map<Eigen::Matrix<double, N, 7, Eigen::RowMajor>> J(jacobians[0]);
      if (inside) {
        Eigen::Matrix<double, 2, 6> du;
        du.leftCols<3>() = B * (Rf.transpose() * Rk);
        du.rightCols<3>() = -du.leftCols<3>() * Hat(p_bk_);
        J.noalias() = G * PoseManifold::Lift<2>(du, Rk, qk);
      } else {
        J.setZero();
      }
    }
    if (want_target) {
      Eigen::Map<Eigen::Matrix<double, N, 7, Eigen::RowMajor>> J(jacobians[1]);
      if (inside) {
        Eigen::Matrix<double, 2, 6> du;
        du.leftCols<3>() = -B;
        du.rightCols<3>() = B * Hat(p_bf);
        J.noalias() = G * PoseManifold::Lift<2>(du, Rf, qf);
      } else {
        J.setZero();
      }
    }
    return true;
  }

  const PhotometricObservation<N>& observation() const { return obs_; }

 private:
  PhotometricObservation<N> obs_;
  Eigen::Vector3d p_bk_;
};

// The automatic-differentiation references.
template <int N>
struct TrackingResidualFunctor {
  explicit TrackingResidualFunctor(const PhotometricObservation<N>& observation)
      : obs(observation), p_bk(observation.HostPointInBody()) {
    obs.CheckTarget();
  }

  template <typename T>
  bool operator()(const T* x, T* residuals) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(x);
    const Eigen::Map<const Eigen::Quaternion<T>> q(x + 3);
    const Eigen::Matrix<T, 3, 1> p_bf = q * p_bk.cast<T>() + t;
    obs.Residuals(p_bf, residuals);
    return true;
  }

  PhotometricObservation<N> obs;
  Eigen::Vector3d p_bk;
};

template <int N>
struct BAResidualFunctor {
  explicit BAResidualFunctor(const PhotometricObservation<N>& observation)
      : obs(observation), p_bk(observation.HostPointInBody()) {
    obs.CheckTarget();
  }

  template <typename T>
  bool operator()(const T* xk, const T* xf, T* residuals) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> tk(xk), tf(xf);
    const Eigen::Map<const Eigen::Quaternion<T>> qk(xk + 3), qf(xf + 3);
    const Eigen::Matrix<T, 3, 1> p_w = qk * p_bk.cast<T>() + tk;
    const Eigen::Matrix<T, 3, 1> p_bf = qf.conjugate() * (p_w - tf);
    obs.Residuals(p_bf, residuals);
    return true;
  }

  PhotometricObservation<N> obs;
  Eigen::Vector3d p_bk;
};

enum class Differentiation { kAnalytic, kAutomatic };

template <int N>
std::unique_ptr<ceres::CostFunction> MakeTrackingFactor(const PhotometricObservation<N>& observation,
                                                        Differentiation differentiation = Differentiation::kAnalytic) {
  if (differentiation == Differentiation::kAnalytic)
    return std::make_unique<PhotometricTrackingFactor<N>>(observation);
  return std::make_unique<ceres::AutoDiffCostFunction<TrackingResidualFunctor<N>, N, 7>>(
      new TrackingResidualFunctor<N>(observation));
}

template <int N>
std::unique_ptr<ceres::CostFunction> MakeBAFactor(const PhotometricObservation<N>& observation,
                                                  Differentiation differentiation = Differentiation::kAnalytic) {
  if (differentiation == Differentiation::kAnalytic) return std::make_unique<PhotometricBAFactor<N>>(observation);
  return std::make_unique<ceres::AutoDiffCostFunction<BAResidualFunctor<N>, N, 7, 7>>(
      new BAResidualFunctor<N>(observation));
}

}  // namespace pdlvo
