#pragma once
// Many robustified photometric residuals over the same pose blocks as ONE
// Ceres residual block that holds the square root of their Gauss-Newton
// system.
//
// Why: with one Ceres block per observation, Ceres' work per residual row
// (ambient-to-tangent Jacobian products, validity checks, copies into the
// dense Jacobian, column scaling, J^T J) cost as much as the photometric math
// itself. Here the members' rows never reach Ceres.
//
// Per member i (residual r_i, tangent Jacobian J_i, s_i = |r_i|^2) the loss
// is applied exactly as Ceres' own Corrector does (ceres/internal/corrector.cc,
// Triggs et al.): with rho', rho'' at s_i,
//   alpha = 1 - sqrt(1 + 2 s rho''/rho')   (0 if rho'' <= 0 or s = 0),
//   r~ = sqrt(rho') / (1 - alpha) r,   J~ = sqrt(rho') (I - alpha r r^T / s) J,
// and the batch accumulates H = sum J~^T J~, g = sum J~^T r~, c = sum rho(s).
// Its residual (D + 1 values, D = 6 x poses) and Jacobian are
//   J_c = [L^T; 0],   r_c = [L^-1 g; sqrt(c - |..|^2)]
// with H = L L^T (Cholesky) where H is well conditioned, otherwise
//   J_c = [Lambda^1/2 V^T; 0],   r_c = [Lambda^-1/2 V^T g; sqrt(c - |..|^2)]
// with H = V Lambda V^T (eigenvalues below a relative 1e-12 dropped), so that
//   J_c^T J_c = H,   J_c^T r_c = g,   |r_c|^2 = c:
// Ceres' cost, gradient and Gauss-Newton model are exactly those it would
// form from one block per member with the loss attached, and its
// Levenberg-Marquardt runs the same iterations. Evaluated without Jacobians
// (candidate steps) only the norm is meaningful: r_c = [sqrt(c); 0 ...].
// Evaluate keeps the last system it formed (see System below), so members
// must not change between calls.
//
// Member requirements: kNumResiduals, kNumPoses (7-parameter pose blocks on
// the PoseManifold), Linearization (a PhotometricLinearization), Frame (what
// a member needs of the poses x, e.g. them composed with its camera's
// extrinsic) with MakeFrame(const PoseEvaluation* x) and SharesFrame(other)
// (true if other's Frame is the same at every x), Evaluate(const Frame&,
// double* residuals, Linearization* lin), and Prefetch(const Frame&), which
// asks the cache for what Evaluate will read. The batch makes each Frame once
// per run of consecutive members that share it: callers order the members
// so that those sharing a Frame come together.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <glog/logging.h>

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "common/cpu_features.h"
#include "factors/loss_factory.h"
#include "factors/photometric_factor.h"
#include "geometry/pose_manifold.h"

namespace pdlvo {

template <typename Member>
class SquareRootBatch final : public ceres::CostFunction {
 public:
  static constexpr int kN = Member::kNumResiduals;
  static constexpr int kPoses = Member::kNumPoses;
  static constexpr int kD = 6 * kPoses;  // tangent dimension of the batch

  // `loss` (not owned) may be null: plain least squares. The factory's
  // Huber loss is evaluated inline, any other through its virtual call.
  SquareRootBatch(std::vector<Member> members, const ceres::LossFunction* loss)
      : members_(std::move(members)), loss_(loss), huber_(dynamic_cast<const HuberLoss*>(loss)) {
    CHECK(!members_.empty()) << "a batch needs at least one member";
    run_begin_ = Runs(members_);
    set_num_residuals(kD + 1);
    for (int b = 0; b < kPoses; ++b) mutable_parameter_block_sizes()->push_back(7);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::array<PoseEvaluation, kPoses> x = MakePoses(parameters, std::make_index_sequence<kPoses>());
    bool want_jacobians = false;
    for (int b = 0; b < kPoses && jacobians != nullptr; ++b) want_jacobians = want_jacobians || jacobians[b] != nullptr;
    Eigen::Map<Eigen::Matrix<double, kD + 1, 1>> r_c(residuals);
    const System& system = SystemAt(parameters, x.data());
    if (!want_jacobians) {
      r_c.setZero();
      r_c[0] = std::sqrt(system.c);
      return true;
    }
    Eigen::Matrix<double, kD + 1, kD> J_c = Eigen::Matrix<double, kD + 1, kD>::Zero();
    r_c.setZero();
    SquareRoot(system.H, system.g, system.c, &J_c, &r_c);
    for (int b = 0; b < kPoses; ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, kD + 1, 7, Eigen::RowMajor>> ambient(jacobians[b]);
      ambient = PoseManifold::Lift<kD + 1>(J_c.template middleCols<6>(6 * b), x[b].R, x[b].q);
    }
    return true;
  }

  int num_members() const { return static_cast<int>(members_.size()); }

  // The robustified system in tangent coordinates of the poses (for tests and
  // diagnostics): returns c = sum rho(s_i) and fills H and g.
  //
  // On x86-64 processors with AVX2 and FMA (asked at run time) this runs a
  // copy of the accumulation compiled for them, with every member's
  // evaluation inlined into it: about 15% less time per member than the
  // portable copy (docs/measurements.md; common/cpu_features.h).
  double NormalEquations(const PoseEvaluation* x, Eigen::Matrix<double, kD, kD>* H,
                         Eigen::Matrix<double, kD, 1>* g) const {
#if PDLVO_AVX2_COPY
    if (CpuHasAvx2Fma())
      return huber_ != nullptr ? NormalEquationsAvx2(InlineHuber{huber_}, x, H, g)
                               : NormalEquationsAvx2(AnyLoss{loss_}, x, H, g);
#endif
    return PortableNormalEquations(x, H, g);
  }

  // The same system from the portable copy, whatever the processor (the two
  // differ by rounding only, fused multiply-adds in one and not the other).
  double PortableNormalEquations(const PoseEvaluation* x, Eigen::Matrix<double, kD, kD>* H,
                                 Eigen::Matrix<double, kD, 1>* g) const {
    return huber_ != nullptr ? Accumulate(InlineHuber{huber_}, x, H, g) : Accumulate(AnyLoss{loss_}, x, H, g);
  }

 private:
  // rho, rho', rho'' of a member's squared norm s, as the accumulation asks
  // for them: any loss through its virtual call (none: rho = s) ...
  struct AnyLoss {
    const ceres::LossFunction* loss;
    void operator()(double s, double rho[3]) const {
      if (loss != nullptr) {
        loss->Evaluate(s, rho);
      } else {
        rho[0] = s;
        rho[1] = 1.0;
        rho[2] = 0.0;
      }
    }
  };
  // ... or the factory's Huber loss, inlined into the accumulation.
  struct InlineHuber {
    const HuberLoss* loss;
    void operator()(double s, double rho[3]) const { loss->Rho(s, rho); }
  };

#if PDLVO_AVX2_COPY
  template <typename Loss>
  __attribute__((target("avx2,fma"), flatten)) double NormalEquationsAvx2(const Loss& loss, const PoseEvaluation* x,
                                                                          Eigen::Matrix<double, kD, kD>* H,
                                                                          Eigen::Matrix<double, kD, 1>* g) const {
    return Accumulate(loss, x, H, g);
  }
#endif

  template <typename Loss>
  __attribute__((always_inline)) double Accumulate(const Loss& loss, const PoseEvaluation* x,
                                                   Eigen::Matrix<double, kD, kD>* H,
                                                   Eigen::Matrix<double, kD, 1>* g) const {
    std::array<double, kD * (kD + 1) / 2> upper{};  // H's upper triangle, column by column
    std::array<double, kD> gradient{};
    double c = 0.0;
    Eigen::Matrix<double, kN, 1> r;
    typename Member::Linearization lin;
    // The members' pixels lie anywhere in images that together outgrow the
    // cache (a window of 6 keyframes x 5 cameras at 616x808 is 60 MB): each
    // member asks for its pixels kPrefetchAhead members before it is
    // evaluated, so that their loads overlap the members in between.
    constexpr std::size_t kPrefetchAhead = 4;
    for (std::size_t run = 0; run + 1 < run_begin_.size(); ++run) {
      const std::size_t end = run_begin_[run + 1];
      const typename Member::Frame frame = members_[run_begin_[run]].MakeFrame(x);
      for (std::size_t i = run_begin_[run]; i < end; ++i) {
        if (i + kPrefetchAhead < end) members_[i + kPrefetchAhead].Prefetch(frame);
        const Member& m = members_[i];
        m.Evaluate(frame, r.data(), &lin);
        // The member's contribution D^T (G~^T G~) D and D^T G~^T r~ needs
        // only the 2 x 2 W = G~^T G~ and the 2-vector v = G~^T r~ (Robustify).
        Eigen::Matrix2d W;
        Eigen::Vector2d v;
        c += Robustify(loss, r, lin.G, &W, &v);
        const Eigen::Matrix<double, 2, kD> WD = W * lin.D;
        // D^T (W D), upper triangle only (H is symmetric), summed in a local
        // array that the compiler can keep apart from the members' data.
        int k = 0;
        for (int col = 0; col < kD; ++col)
          for (int row = 0; row <= col; ++row, ++k) upper[k] += lin.D(0, row) * WD(0, col) + lin.D(1, row) * WD(1, col);
        for (int col = 0; col < kD; ++col) gradient[col] += lin.D(0, col) * v[0] + lin.D(1, col) * v[1];
      }
    }
    int k = 0;
    for (int col = 0; col < kD; ++col)
      for (int row = 0; row <= col; ++row, ++k) (*H)(row, col) = (*H)(col, row) = upper[k];
    for (int col = 0; col < kD; ++col) (*g)[col] = gradient[col];
    return c;
  }

  template <std::size_t... B>
  static std::array<PoseEvaluation, kPoses> MakePoses(double const* const* parameters, std::index_sequence<B...>) {
    return {PoseEvaluation(parameters[B])...};
  }

  // The starts of the runs of consecutive members that share a Frame, and
  // the end of the last.
  static std::vector<std::size_t> Runs(const std::vector<Member>& members) {
    std::vector<std::size_t> begin = {0};
    for (std::size_t i = 1; i < members.size(); ++i)
      if (!members[begin.back()].SharesFrame(members[i])) begin.push_back(i);
    begin.push_back(members.size());
    return begin;
  }

  // The robustified system at the given parameters, formed at most once per
  // point: Ceres' Levenberg-Marquardt asks for the cost at a candidate and,
  // when it takes the step, for the Jacobian at that same point. Forming the
  // whole system with the cost turns the second pass into a lookup; a
  // rejected candidate costs the accumulation it did not need, not a second
  // sampling of every image. (Not for concurrent calls on one batch; Ceres
  // evaluates a residual block on one thread at a time.)
  struct System {
    bool valid = false;
    std::array<double, 7 * kPoses> parameters{};
    Eigen::Matrix<double, kD, kD> H;
    Eigen::Matrix<double, kD, 1> g;
    double c = 0.0;
  };

  const System& SystemAt(double const* const* parameters, const PoseEvaluation* x) const {
    bool same = system_.valid;
    for (int b = 0; b < kPoses && same; ++b)
      same = std::equal(parameters[b], parameters[b] + 7, system_.parameters.begin() + 7 * b);
    if (!same) {
      system_.c = NormalEquations(x, &system_.H, &system_.g);
      for (int b = 0; b < kPoses; ++b) std::copy(parameters[b], parameters[b] + 7, system_.parameters.begin() + 7 * b);
      system_.valid = true;
    }
    return system_;
  }

  // A square root of the system: J_c^T J_c = H, J_c^T r_c = g, |r_c|^2 = c.
  // Where H is well conditioned (tracking's single pose, nearly always),
  // its Cholesky factor H = L L^T gives J_c = [L^T; 0], r_c = [L^-1 g; ..];
  // otherwise (a BA pair sees relative motion only: 6 of its 12 directions)
  // the eigen-decomposition H = V Lambda V^T with the eigenvalues below a
  // relative 1e-12 dropped. Both explain g^T H^+ g of the cost; the last
  // entry carries the rest.
  static void SquareRoot(const Eigen::Matrix<double, kD, kD>& H, const Eigen::Matrix<double, kD, 1>& g, double c,
                         Eigen::Matrix<double, kD + 1, kD>* J_c, Eigen::Map<Eigen::Matrix<double, kD + 1, 1>>* r_c) {
    double explained = 0.0;
    const Eigen::LLT<Eigen::Matrix<double, kD, kD>> cholesky(H);
    const auto& L = cholesky.matrixLLT();
    const double largest = H.diagonal().maxCoeff();
    bool well_conditioned = cholesky.info() == Eigen::Success && largest > 0.0;
    for (int k = 0; k < kD && well_conditioned; ++k) well_conditioned = L(k, k) * L(k, k) > 1e-10 * largest;
    if (well_conditioned) {
      J_c->template topRows<kD>() = cholesky.matrixU();
      const Eigen::Matrix<double, kD, 1> y = cholesky.matrixL().solve(g);
      r_c->template head<kD>() = y;
      explained = y.squaredNorm();
    } else {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kD, kD>> eigen(H);
      const auto& lambda = eigen.eigenvalues();
      const double threshold = 1e-12 * std::max(lambda.maxCoeff(), 0.0);
      for (int k = 0; k < kD; ++k) {
        if (!(lambda[k] > threshold)) continue;
        const double root = std::sqrt(lambda[k]);
        J_c->row(k) = root * eigen.eigenvectors().col(k).transpose();
        (*r_c)[k] = eigen.eigenvectors().col(k).dot(g) / root;
        explained += (*r_c)[k] * (*r_c)[k];
      }
    }
    (*r_c)[kD] = std::sqrt(std::max(0.0, c - explained));
  }

  // Ceres' Corrector on one member (its residuals r and image gradients G,
  // the factor of the Jacobian the correction acts on), in the form the
  // accumulation needs: with k = alpha / s,
  //   G~^T G~ = rho' G^T (I - k r r^T)^2 G = rho' (G^T G - (2k - k^2 s) G^T r r^T G),
  //   G~^T r~ = rho' / (1 - alpha) (1 - k s) G^T r = rho' G^T r,
  // so no square root is taken unless the loss has curvature (rho'' > 0).
  // Fills W = G~^T G~ and v = G~^T r~; returns rho(s).
  template <typename Loss>
  static double Robustify(const Loss& loss, const Eigen::Matrix<double, kN, 1>& r,
                          const Eigen::Matrix<double, kN, 2>& G, Eigen::Matrix2d* W, Eigen::Vector2d* v) {
    *W = G.transpose() * G;
    *v = G.transpose() * r;
    const double s = r.squaredNorm();
    double rho[3];
    loss(s, rho);
    if (s > 0.0 && rho[2] > 0.0) {
      const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * s * rho[2] / rho[1]);
      *W -= ((2.0 * alpha - alpha * alpha) / s) * (*v * v->transpose());
    }
    *W *= rho[1];
    *v *= rho[1];
    return rho[0];
  }

  std::vector<Member> members_;
  std::vector<std::size_t> run_begin_;  // Runs(members_)
  const ceres::LossFunction* loss_;
  const HuberLoss* huber_;  // loss_ if it is the factory's Huber loss, else null
  mutable System system_;
};

}  // namespace pdlvo
