// Time of one residual-block evaluation with Jacobians, analytic vs automatic
// differentiation, tracking and BA forms, 8-pixel DSO pattern; and the time
// per member of a square-root batch forming its Gauss-Newton system (what
// tracking and BA spend per block and iteration).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "factors/loss_factory.h"
#include "factors/photometric_factor.h"
#include "factors/square_root_batch.h"

namespace pdlvo {
namespace {

constexpr int kWidth = 616, kHeight = 808, kNumBlocks = 1024;

struct Scene {
  Scene() : image(kHeight, kWidth), sampler() {
    for (int v = 0; v < kHeight; ++v)
      for (int u = 0; u < kWidth; ++u)
        image(v, u) =
            static_cast<float>(128 + 60 * std::sin(0.11 * u) * std::cos(0.09 * v) + 30 * std::sin(0.013 * u * v / 50));
    sampler = ImageSampler(image);
    camera = PinholeCamera{kWidth, kHeight, 207.6, 210.2, 307.9, 403.8};
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> U(40, kWidth - 41), V(40, kHeight - 41), D(3, 30), I(0, 255);
    for (int i = 0; i < kNumBlocks; ++i) {
      PhotometricObservation<8> obs;
      obs.host_camera = obs.target_camera = camera;
      obs.host_pixel = Eigen::Vector2d(U(rng), V(rng));
      obs.host_depth = D(rng);
      obs.target_image = &sampler;
      obs.offsets = DsoPattern8();
      for (double& h : obs.host_intensities) h = I(rng);
      observations.push_back(obs);
    }
  }
  ImageF image;
  ImageSampler sampler;
  PinholeCamera camera;
  std::vector<PhotometricObservation<8>> observations;
};

const Scene& TheScene() {
  static const Scene scene;
  return scene;
}

void Run(benchmark::State& state, bool ba, Differentiation differentiation) {
  const Scene& scene = TheScene();
  std::vector<std::unique_ptr<ceres::CostFunction>> factors;
  for (const auto& obs : scene.observations)
    factors.push_back(ba ? MakeBAFactor<8>(obs, differentiation) : MakeTrackingFactor<8>(obs, differentiation));
  const Eigen::Isometry3d motion =
      MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(0.05, 0.01, 0.1));
  const auto x = PoseToVector(motion);
  const auto xk = PoseToVector(Eigen::Isometry3d::Identity());
  const auto xf = PoseToVector(motion.inverse());
  const double* tracking_params[1] = {x.data()};
  const double* ba_params[2] = {xk.data(), xf.data()};
  double residuals[8], J0[56], J1[56];
  double* jacobians[2] = {J0, J1};
  std::size_t i = 0;
  for (auto _ : state) {
    factors[i]->Evaluate(ba ? ba_params : tracking_params, residuals, jacobians);
    benchmark::DoNotOptimize(residuals);
    benchmark::DoNotOptimize(J0);
    i = (i + 1) % factors.size();
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename Member>
void RunBatch(benchmark::State& state) {
  const Scene& scene = TheScene();
  std::vector<Member> members;
  for (const auto& obs : scene.observations) members.emplace_back(obs);
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss("huber", 9.0, 8);
  const SquareRootBatch<Member> batch(std::move(members), loss.get());
  const Eigen::Isometry3d motion =
      MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(0.05, 0.01, 0.1));
  const auto x = PoseToVector(motion);
  const auto xk = PoseToVector(Eigen::Isometry3d::Identity());
  const auto xf = PoseToVector(motion.inverse());
  const std::array<PoseEvaluation, 2> poses =
      Member::kNumPoses == 1 ? std::array<PoseEvaluation, 2>{PoseEvaluation(x.data()), PoseEvaluation(x.data())}
                             : std::array<PoseEvaluation, 2>{PoseEvaluation(xk.data()), PoseEvaluation(xf.data())};
  Eigen::Matrix<double, 6 * Member::kNumPoses, 6 * Member::kNumPoses> H;
  Eigen::Matrix<double, 6 * Member::kNumPoses, 1> g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(batch.NormalEquations(poses.data(), &H, &g));
    benchmark::DoNotOptimize(H);
  }
  state.SetItemsProcessed(state.iterations() * batch.num_members());
}

void BM_TrackingAnalytic(benchmark::State& s) { Run(s, false, Differentiation::kAnalytic); }
void BM_TrackingAutodiff(benchmark::State& s) { Run(s, false, Differentiation::kAutomatic); }
void BM_BAAnalytic(benchmark::State& s) { Run(s, true, Differentiation::kAnalytic); }
void BM_BAAutodiff(benchmark::State& s) { Run(s, true, Differentiation::kAutomatic); }
BENCHMARK(BM_TrackingAnalytic);
BENCHMARK(BM_TrackingAutodiff);
BENCHMARK(BM_BAAnalytic);
BENCHMARK(BM_BAAutodiff);
void BM_TrackingBatch(benchmark::State& s) { RunBatch<TrackingResidual<8>>(s); }
void BM_BABatch(benchmark::State& s) { RunBatch<BAResidual<8>>(s); }
BENCHMARK(BM_TrackingBatch);
BENCHMARK(BM_BABatch);

}  // namespace
}  // namespace pdlvo

BENCHMARK_MAIN();
