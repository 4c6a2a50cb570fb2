#pragma once
// Photometric cost functions (docs/design.md 4.1), parameterised only by body poses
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
// and, for Ceres, lifted to the 7 ambient columns with
// J_ambient = J_tangent * MinusJacobian(x), so that Ceres'
// J_ambient * PlusJacobian(x) gives J_tangent back.
#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <array>
#include <memory>
#include <optional>
#include <utility>

#include "factors/photometric_observation.h"
#include "geometry/pose_manifold.h"

namespace pdlvo {

// A body pose [t, q] unpacked once per evaluation (shared by every residual
// of a batch that reads the same parameter block).
struct PoseEvaluation {
  explicit PoseEvaluation(const double* x) : t(x), q(x + 3), R(q.toRotationMatrix()) {}
  Eigen::Vector3d t;
  Eigen::Quaterniond q;
  Eigen::Matrix3d R;
};

// The linearisation of one observation over P poses, kept factored:
//   d r / d delta = G * D,  G (N x 2) the image gradients at the pattern
//   pixels, D (2 x 6P) the motion of the projected pixel in the poses'
//   tangent spaces. Outside the image G and D are zero.
// Batches accumulate D^T (G^T G) D instead of the full N x 6P product.
template <int N, int P>
struct PhotometricLinearization {
  Eigen::Matrix<double, N, 2> G;
  Eigen::Matrix<double, 2, 6 * P> D;
};

// The analytic tracking residual of one observation (x[0] = T_cur_kf).
// Plain data, so that a batch can hold many (factors/square_root_batch.h).
//
// It is evaluated in the target camera: with the keyframe body seen from the
// target camera, T_c = T_targetcam_body x (its Frame, which every residual of
// the same target view shares, so a batch composes it once per view),
//   p_cl = R_c p_bk + t_c,   d p_cl / d delta = R_c [I, -[p_bk]x],
// and with P = d u' / d p_cl the factor D = [P R_c, -P R_c [p_bk]x], whose
// rows are d^T and (p_bk x d)^T for each row d^T of P R_c.
template <int N>
struct TrackingResidual {
  static constexpr int kNumResiduals = N;
  static constexpr int kNumPoses = 1;
  using Linearization = PhotometricLinearization<N, 1>;

  struct Frame {
    Eigen::Matrix3d R;  // R_targetcam_kf
    Eigen::Vector3d t;
  };

  // Keeps a view of `observation`, which must outlive the residual (a
  // batch's members point into the caller's blocks instead of copying them).
  explicit TrackingResidual(const PhotometricObservation<N>& observation)
      : obs(&observation), p_bk(observation.HostPointInBody()) {
    obs->CheckTarget();
  }

  Frame MakeFrame(const PoseEvaluation* x) const {
    const Eigen::Matrix3d& R_cl_b = obs->T_targetcam_body.linear();
    return {R_cl_b * x[0].R, R_cl_b * x[0].t + obs->T_targetcam_body.translation()};
  }

  // True if `other` composes the same Frame at every x.
  bool SharesFrame(const TrackingResidual& other) const {
    return obs->T_targetcam_body.matrix() == other.obs->T_targetcam_body.matrix();
  }

  // The point in the target camera.
  Eigen::Vector3d CameraPoint(const Frame& frame) const { return frame.R * p_bk + frame.t; }

  void Prefetch(const Frame& frame) const { obs->PrefetchInCamera(CameraPoint(frame)); }

  // Residuals, and their linearisation when `lin` is not null.
  void Evaluate(const Frame& frame, double* residuals, Linearization* lin) const {
    const Eigen::Vector3d p_cl = CameraPoint(frame);
    if (lin == nullptr) {
      obs->ResidualsInCamera(p_cl, residuals, nullptr, nullptr);
      return;
    }
    Eigen::Matrix<double, 2, 3> P;
    obs->ResidualsInCamera(p_cl, residuals, &lin->G, &P);  // G, P zero outside
    for (int row = 0; row < 2; ++row) {
      const Eigen::Vector3d d = frame.R.transpose() * P.row(row).transpose();
      lin->D.template block<1, 3>(row, 0) = d.transpose();
      lin->D.template block<1, 3>(row, 3) = p_bk.cross(d).transpose();
    }
  }

  const PhotometricObservation<N>* obs;
  Eigen::Vector3d p_bk;
};

// The analytic BA residual: x[0] = T_w_bk (host), x[1] = T_w_bf (target).
//
// First-estimate Jacobians (docs/design.md 4.4): a pose given a first
// estimate (pose storage, e.g. where the marginalisation prior was
// linearised) enters the geometric factor D at that estimate, while the
// residuals and the image gradients G stay at the current one (DSO's split).
// The residual then changes along D's null space at the first estimates, the
// same gauge the prior keeps, however far the current estimate has moved.
template <int N>
struct BAResidual {
  static constexpr int kNumResiduals = N;
  static constexpr int kNumPoses = 2;
  using Linearization = PhotometricLinearization<N, 2>;

  // The poses themselves: BA residuals compose nothing per view.
  struct Frame {
    const PoseEvaluation* x;
  };

  // Keeps a view of `observation`, which must outlive the residual.
  // first_estimates: host, target (pose storage, read here); null = the
  // current estimate.
  explicit BAResidual(const PhotometricObservation<N>& observation,
                      std::array<const double*, 2> first_estimates = {nullptr, nullptr})
      : obs(&observation), p_bk(observation.HostPointInBody()) {
    obs->CheckTarget();
    for (int i = 0; i < 2; ++i)
      if (first_estimates[i] != nullptr) first_estimate[i].emplace(first_estimates[i]);
  }

  // The point in the target body frame with the host at k and the target at f.
  Eigen::Vector3d TargetPoint(const PoseEvaluation& k, const PoseEvaluation& f) const {
    return f.R.transpose() * (k.R * p_bk + k.t - f.t);
  }

  Frame MakeFrame(const PoseEvaluation* x) const { return {x}; }
  bool SharesFrame(const BAResidual&) const { return true; }

  void Prefetch(const Frame& frame) const { obs->PrefetchTarget(TargetPoint(frame.x[0], frame.x[1])); }

  void Evaluate(const Frame& frame, double* residuals, Linearization* lin) const {
    const PoseEvaluation& k = frame.x[0];
    const PoseEvaluation& f = frame.x[1];
    const Eigen::Vector3d p_bf = TargetPoint(k, f);
    if (lin == nullptr) {
      obs->ResidualsAndJacobian(p_bf, residuals, nullptr, nullptr);
      return;
    }
    Eigen::Matrix<double, 2, 3> B;
    const bool inside = obs->ResidualsAndJacobian(p_bf, residuals, &lin->G, &B);  // G, B zero outside
    if (inside && (first_estimate[0] || first_estimate[1])) {
      const PoseEvaluation& k0 = first_estimate[0] ? *first_estimate[0] : k;
      const PoseEvaluation& f0 = first_estimate[1] ? *first_estimate[1] : f;
      const Eigen::Vector3d p_bf0 = TargetPoint(k0, f0);
      Geometry(obs->ProjectionJacobian(p_bf0), k0, f0, p_bf0, &lin->D);
      return;
    }
    Geometry(B, k, f, p_bf, &lin->D);
  }

  // D for the projection Jacobian B at the poses k, f, where the point is p_bf.
  void Geometry(const Eigen::Matrix<double, 2, 3>& B, const PoseEvaluation& k, const PoseEvaluation& f,
                const Eigen::Vector3d& p_bf, Eigen::Matrix<double, 2, 12>* D) const {
    auto host = D->template leftCols<6>();
    auto target = D->template rightCols<6>();
    host.template leftCols<3>() = B * (f.R.transpose() * k.R);
    host.template rightCols<3>() = -host.template leftCols<3>() * Hat(p_bk);
    target.template leftCols<3>() = -B;
    target.template rightCols<3>() = B * Hat(p_bf);
  }

  const PhotometricObservation<N>* obs;
  Eigen::Vector3d p_bk;
  std::array<std::optional<PoseEvaluation>, 2> first_estimate;  // host, target, unpacked once
};

// One Ceres block per observation: G * D per pose, lifted to the 7 ambient
// columns Ceres asks for.
template <typename Residual, int... BlockSizes>
class PhotometricFactor final : public ceres::SizedCostFunction<Residual::kNumResiduals, BlockSizes...> {
 public:
  static constexpr int kN = Residual::kNumResiduals;
  static constexpr int kPoses = Residual::kNumPoses;

  // Owns a copy of the observation; `args` follow it to the Residual's
  // constructor (e.g. BAResidual's first estimates).
  template <typename... Args>
  explicit PhotometricFactor(const PhotometricObservation<kN>& observation, Args&&... args)
      : observation_(observation), residual_(observation_, std::forward<Args>(args)...) {}
  PhotometricFactor(const PhotometricFactor&) = delete;
  PhotometricFactor& operator=(const PhotometricFactor&) = delete;

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::array<PoseEvaluation, kPoses> x = MakePoses(parameters, std::make_index_sequence<kPoses>());
    const typename Residual::Frame frame = residual_.MakeFrame(x.data());
    if (jacobians == nullptr) {
      residual_.Evaluate(frame, residuals, nullptr);
      return true;
    }
    typename Residual::Linearization lin;
    residual_.Evaluate(frame, residuals, &lin);
    for (int b = 0; b < kPoses; ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, kN, 7, Eigen::RowMajor>> ambient(jacobians[b]);
      const Eigen::Matrix<double, 2, 6> D = lin.D.template middleCols<6>(6 * b);
      ambient.noalias() = lin.G * PoseManifold::Lift<2>(D, x[b].R, x[b].q);
    }
    return true;
  }

 private:
  template <std::size_t... B>
  static std::array<PoseEvaluation, kPoses> MakePoses(double const* const* parameters, std::index_sequence<B...>) {
    return {PoseEvaluation(parameters[B])...};
  }

  PhotometricObservation<kN> observation_;
  Residual residual_;  // views observation_
};

template <int N>
using PhotometricTrackingFactor = PhotometricFactor<TrackingResidual<N>, 7>;
template <int N>
using PhotometricBAFactor = PhotometricFactor<BAResidual<N>, 7, 7>;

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
  if (differentiation == Differentiation::kAnalytic) return std::make_unique<PhotometricTrackingFactor<N>>(observation);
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
