#include "evaluation/trajectory_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "common/errors.h"
#include "evaluation/trajectory_association.h"
#include "io/trajectory_io.h"
#include "testing/shared_data.h"

namespace pdlvo {
namespace {

const std::string kTrajectories = PDLVO_SHARED_DIR "/data/trajectories/";

// ---------------------------------------------------------------------------
// An independent reference for the TUM files, where no evo figure exists
// (evo cannot be run here). It follows evo's algorithm step by step but shares
// no code and no method with the library: brute-force association over the
// whole longer list, Horn's closed-form quaternion method for the alignment
// (instead of an SVD), plain 4x4 matrices for the RPE, and Welford /
// nth_element for the statistics.

struct ReferencePairs {
  std::vector<size_t> ref, est;
};

// evo sync.associate_trajectories + matching_time_indices, written out.
ReferencePairs BruteForceAssociation(const Trajectory& ref, const Trajectory& est,
                                     double max_diff) {
  const bool est_longer = est.size() > ref.size();
  const Trajectory& shorter = est_longer ? ref : est;
  const Trajectory& longer = est_longer ? est : ref;
  ReferencePairs pairs;
  for (size_t i = 0; i < shorter.size(); ++i) {
    size_t best = 0;
    for (size_t j = 1; j < longer.size(); ++j) {
      if (std::abs(longer[j].t - shorter[i].t) < std::abs(longer[best].t - shorter[i].t)) {
        best = j;
      }
    }
    if (std::abs(longer[best].t - shorter[i].t) <= max_diff) {
      pairs.ref.push_back(est_longer ? i : best);
      pairs.est.push_back(est_longer ? best : i);
    }
  }
  return pairs;
}

struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double c = 1.0;
};

// Horn, "Closed-form solution of absolute orientation using unit
// quaternions", JOSA A 1987: the rotation taking the centred x onto the
// centred y is the eigenvector of the largest eigenvalue of N(S); the scale
// minimising sum |y - (c R x + t)|^2 is sum y'.R x' / sum |x'|^2.
Similarity HornAlignment(const std::vector<Eigen::Vector3d>& x,
                         const std::vector<Eigen::Vector3d>& y, bool with_scale) {
  Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(y.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < x.size(); ++i) S += (x[i] - mx) * (y[i] - my).transpose();
  Eigen::Matrix4d N;
  N << S(0, 0) + S(1, 1) + S(2, 2), S(1, 2) - S(2, 1), S(2, 0) - S(0, 2), S(0, 1) - S(1, 0),
      S(1, 2) - S(2, 1), S(0, 0) - S(1, 1) - S(2, 2), S(0, 1) + S(1, 0), S(2, 0) + S(0, 2),
      S(2, 0) - S(0, 2), S(0, 1) + S(1, 0), -S(0, 0) + S(1, 1) - S(2, 2), S(1, 2) + S(2, 1),
      S(0, 1) - S(1, 0), S(2, 0) + S(0, 2), S(1, 2) + S(2, 1), -S(0, 0) - S(1, 1) + S(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(N);
  const Eigen::Vector4d q = solver.eigenvectors().col(3);  // largest eigenvalue last
  Similarity sim;
  sim.R = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  if (with_scale) {
    double num = 0.0, den = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      num += (y[i] - my).dot(sim.R * (x[i] - mx));
      den += (x[i] - mx).squaredNorm();
    }
    sim.c = num / den;
  }
  sim.t = my - sim.c * sim.R * mx;
  return sim;
}

std::vector<Eigen::Vector3d> Positions(const Trajectory& trajectory,
                                       const std::vector<size_t>& ids) {
  std::vector<Eigen::Vector3d> positions;
  for (size_t id : ids) positions.push_back(trajectory[id].T_w_b.translation());
  return positions;
}

std::vector<Eigen::Matrix4d> Matrices(const Trajectory& trajectory,
                                      const std::vector<size_t>& ids) {
  std::vector<Eigen::Matrix4d> poses;
  for (size_t id : ids) poses.push_back(trajectory[id].T_w_b.matrix());
  return poses;
}

std::vector<size_t> AllIds(size_t n) {
  std::vector<size_t> ids(n);
  for (size_t i = 0; i < n; ++i) ids[i] = i;
  return ids;
}

struct ReferenceStats {
  double rmse, mean, median, std, min, max;
  size_t count;
};

ReferenceStats ReferenceStatistics(std::vector<double> e) {
  ReferenceStats s{};
  s.count = e.size();
  double mean = 0.0, m2 = 0.0, squares = 0.0;
  for (size_t k = 0; k < e.size(); ++k) {  // Welford
    const double delta = e[k] - mean;
    mean += delta / static_cast<double>(k + 1);
    m2 += delta * (e[k] - mean);
    squares += e[k] * e[k];
  }
  s.mean = mean;
  s.std = std::sqrt(m2 / static_cast<double>(e.size()));
  s.rmse = std::sqrt(squares / static_cast<double>(e.size()));
  s.min = *std::min_element(e.begin(), e.end());
  s.max = *std::max_element(e.begin(), e.end());
  const size_t h = e.size() / 2;
  std::nth_element(e.begin(), e.begin() + h, e.end());
  const double upper = e[h];
  if (e.size() % 2 == 1) {
    s.median = upper;
  } else {
    s.median = 0.5 * (*std::max_element(e.begin(), e.begin() + h) + upper);
  }
  return s;
}

// APE translation part: |c R p_est + t - p_ref| after Horn alignment.
std::vector<double> ReferenceApeErrors(const std::vector<Eigen::Vector3d>& ref,
                                       const std::vector<Eigen::Vector3d>& est,
                                       const Similarity& sim) {
  std::vector<double> errors;
  for (size_t i = 0; i < ref.size(); ++i) {
    errors.push_back((sim.c * sim.R * est[i] + sim.t - ref[i]).norm());
  }
  return errors;
}

// evo filters.filter_pairs_by_index / filter_pairs_by_path (consecutive
// pairs), transliterated.
std::vector<std::pair<size_t, size_t>> ReferencePairIds(const std::vector<Eigen::Matrix4d>& poses,
                                                        double delta, bool metres) {
  std::vector<size_t> ids;
  if (!metres) {
    for (size_t i = 0; i < poses.size(); i += static_cast<size_t>(delta)) ids.push_back(i);
  } else {
    Eigen::Matrix4d previous = poses[0];
    double current_path = 0.0;
    for (size_t i = 0; i < poses.size(); ++i) {
      current_path += (poses[i].block<3, 1>(0, 3) - previous.block<3, 1>(0, 3)).norm();
      previous = poses[i];
      if (current_path >= delta) {
        ids.push_back(i);
        current_path = 0.0;
      }
    }
  }
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t k = 1; k < ids.size(); ++k) pairs.push_back({ids[k - 1], ids[k]});
  return pairs;
}

// evo's lie.se3_inverse: [R^T, -R^T t], also for the KITTI ground truth whose
// 7-digit rotations are orthonormal only to ~1e-7 (a true matrix inverse
// would move the 100 m RPE by ~1e-6 m).
Eigen::Matrix4d RigidInverse(const Eigen::Matrix4d& p) {
  Eigen::Matrix4d inverse = Eigen::Matrix4d::Identity();
  inverse.topLeftCorner<3, 3>() = p.topLeftCorner<3, 3>().transpose();
  inverse.topRightCorner<3, 1>() = -p.topLeftCorner<3, 3>().transpose() * p.topRightCorner<3, 1>();
  return inverse;
}

// evo RPE translation part; the estimate is aligned first (positions scaled,
// then left-multiplied by [R|t]) and the pairs are chosen on it.
std::vector<double> ReferenceRpeErrors(const std::vector<Eigen::Matrix4d>& Q,
                                       std::vector<Eigen::Matrix4d> P, const Similarity& sim,
                                       double delta, bool metres) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  A.topLeftCorner<3, 3>() = sim.R;
  A.topRightCorner<3, 1>() = sim.t;
  for (Eigen::Matrix4d& p : P) {
    p.topRightCorner<3, 1>() *= sim.c;
    p = A * p;
  }
  std::vector<double> errors;
  for (const auto& [i, j] : ReferencePairIds(P, delta, metres)) {
    const Eigen::Matrix4d Q_rel = RigidInverse(Q[i]) * Q[j];
    const Eigen::Matrix4d P_rel = RigidInverse(P[i]) * P[j];
    errors.push_back((RigidInverse(Q_rel) * P_rel).topRightCorner<3, 1>().norm());
  }
  return errors;
}

void ExpectStatsNear(const ErrorStatistics& s, const ReferenceStats& r, double tolerance) {
  EXPECT_EQ(s.count, r.count);
  EXPECT_NEAR(s.rmse, r.rmse, tolerance);
  EXPECT_NEAR(s.mean, r.mean, tolerance);
  EXPECT_NEAR(s.median, r.median, tolerance);
  EXPECT_NEAR(s.std, r.std, tolerance);
  EXPECT_NEAR(s.min, r.min, tolerance);
  EXPECT_NEAR(s.max, r.max, tolerance);
}

// ---------------------------------------------------------------------------
// Statistics.

TEST(TrajectoryMetrics, StatisticsFollowNumpy) {
  // {3, 1, 2, 4}: mean 2.5, median (2 + 3) / 2, population variance 1.25,
  // sse 9 + 1 + 4 + 16 = 30, rmse sqrt(30 / 4).
  const ErrorStatistics s = ComputeStatistics({3.0, 1.0, 2.0, 4.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_EQ(ComputeStatistics({5.0, 1.0, 3.0}).median, 3.0);
  EXPECT_THROW(ComputeStatistics({}), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Association on hand-made stamps.

Trajectory Stamps(const std::vector<double>& stamps) {
  Trajectory trajectory;
  for (double t : stamps) trajectory.push_back({t, Eigen::Isometry3d::Identity()});
  return trajectory;
}

std::vector<std::pair<size_t, size_t>> AsPairs(const std::vector<IndexPair>& pairs) {
  std::vector<std::pair<size_t, size_t>> out;
  for (const IndexPair& p : pairs) out.push_back({p.ref, p.est});
  return out;
}

using Pairs = std::vector<std::pair<size_t, size_t>>;

TEST(TrajectoryAssociation, NearestWithinMaxDiff) {
  // The estimate is shorter: each of its stamps looks for the nearest
  // reference stamp. 0.1099 is 0.0099 s from 0.1 (kept), 0.2101 is 0.0101 s
  // from 0.2 (just outside 0.01 s, dropped), 0.35 is 0.05 s away (dropped).
  const Trajectory ref = Stamps({0.0, 0.1, 0.2, 0.3, 0.4});
  const Trajectory est = Stamps({0.005, 0.1099, 0.2101, 0.35});
  EXPECT_EQ(AsPairs(AssociateByTime(ref, est)), (Pairs{{0, 0}, {1, 1}}));
  EXPECT_EQ(AsPairs(AssociateByTime(ref, est, 0.0102)), (Pairs{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(AsPairs(AssociateByTime(ref, est, 0.0)), Pairs{});
  EXPECT_EQ(AsPairs(AssociateByTime(Stamps({1.0}), Stamps({1.0}), 0.0)), (Pairs{{0, 0}}));
}

TEST(TrajectoryAssociation, IteratesTheShorterTrajectoryAndTakesTheFirstOnTies) {
  // Reference shorter: reference stamps are iterated. 1.0 is 0.25 s from
  // both 0.75 and 1.25 (exact in binary): the first (0.75) wins.
  EXPECT_EQ(AsPairs(AssociateByTime(Stamps({1.0, 2.0}), Stamps({0.75, 1.25, 1.5, 2.0}), 0.3)),
            (Pairs{{0, 0}, {1, 3}}));
  // Same length: the estimate is iterated, the reference searched; a
  // reference pose may be used twice.
  EXPECT_EQ(AsPairs(AssociateByTime(Stamps({1.0, 1.5, 9.0}), Stamps({1.25, 1.375, 3.0}), 0.3)),
            (Pairs{{0, 0}, {1, 1}}));
  EXPECT_EQ(AsPairs(AssociateByTime(Stamps({1.0, 2.0, 3.0}), Stamps({1.0, 1.125, 5.0}), 0.25)),
            (Pairs{{0, 0}, {0, 1}}));
  // Duplicate reference stamps: the first of them is taken.
  EXPECT_EQ(AsPairs(AssociateByTime(Stamps({1.0, 1.0, 2.0}), Stamps({1.0, 2.0}), 0.01)),
            (Pairs{{0, 0}, {2, 1}}));
  EXPECT_THROW(AssociateByTime(Stamps({2.0, 1.0}), Stamps({1.0}), 0.01), std::invalid_argument);
}

TEST(TrajectoryAssociation, MatchesBruteForceOnRandomStamps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.0, 0.02);
  std::bernoulli_distribution repeat(0.1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> a, b;
    double t = 1.3e9;
    for (int i = 0; i < 40 + trial % 7; ++i) a.push_back(t += repeat(rng) ? 0.0 : step(rng));
    t = 1.3e9 + step(rng);
    for (int i = 0; i < 40 + trial % 5; ++i) b.push_back(t += repeat(rng) ? 0.0 : step(rng));
    const Trajectory ref = Stamps(a), est = Stamps(b);
    const ReferencePairs expected = BruteForceAssociation(ref, est, 0.005);
    const std::vector<IndexPair> pairs = AssociateByTime(ref, est, 0.005);
    ASSERT_EQ(pairs.size(), expected.ref.size()) << trial;
    for (size_t k = 0; k < pairs.size(); ++k) {
      EXPECT_EQ(pairs[k].ref, expected.ref[k]) << trial;
      EXPECT_EQ(pairs[k].est, expected.est[k]) << trial;
    }
  }
}

// ---------------------------------------------------------------------------
// Hand-made APE / RPE.

Trajectory Line(size_t n, double step) {
  Trajectory trajectory;
  for (size_t i = 0; i < n; ++i) {
    StampedPose pose;
    pose.t = static_cast<double>(i);
    pose.T_w_b.translation() = Eigen::Vector3d(step * static_cast<double>(i), 0.0, 0.0);
    trajectory.push_back(pose);
  }
  return trajectory;
}

TEST(TrajectoryMetrics, ApeOfAShiftedCopy) {
  Trajectory ref = Line(10, 1.0);
  ref[3].T_w_b.translation().y() = 1.0;  // not collinear, so SE(3) is determined
  Trajectory est = ref;
  for (StampedPose& pose : est) pose.T_w_b.translation() += Eigen::Vector3d(0.0, 3.0, 4.0);
  const ApeResult none = ComputeApe(ref, est, Alignment::kNone);
  EXPECT_NEAR(none.stats.rmse, 5.0, 1e-12);
  EXPECT_NEAR(none.stats.std, 0.0, 1e-12);
  const ApeResult se3 = ComputeApe(ref, est, Alignment::kSE3);
  EXPECT_LT(se3.stats.max, 1e-12);
  EXPECT_NEAR(se3.path_length_m, 7.0 + 2.0 * std::sqrt(2.0), 1e-12);
  EXPECT_THROW(ComputeApe(ref, Line(9, 1.0), Alignment::kNone), std::invalid_argument);
  EXPECT_THROW(ComputeApe(Line(10, 1.0), Line(10, 2.0), Alignment::kSE3), InputError);
}

TEST(TrajectoryMetrics, PairsFollowEvo) {
  EXPECT_EQ(PairsByFrames(10, 3).size(), 3u);
  EXPECT_EQ(PairsByFrames(10, 3)[2].i, 6u);
  EXPECT_EQ(PairsByFrames(10, 3)[2].j, 9u);
  EXPECT_TRUE(PairsByFrames(3, 3).empty());
  // Steps of 1 m, delta 2 m: ids 2, 4, 6 (pose 0 is not one, as in evo).
  const std::vector<PosePair> by_path = PairsByPath(Line(8, 1.0), 2.0);
  ASSERT_EQ(by_path.size(), 2u);
  EXPECT_EQ(by_path[0].i, 2u);
  EXPECT_EQ(by_path[0].j, 4u);
  EXPECT_EQ(by_path[1].i, 4u);
  EXPECT_EQ(by_path[1].j, 6u);
}

TEST(TrajectoryMetrics, RpeOfAStretchedCopy) {
  // Steps of 1.1 m against 1 m: every relative translation is 0.1 m too long.
  const RpeResult rpe = ComputeRpe(Line(11, 1.0), Line(11, 1.1), {});
  EXPECT_EQ(rpe.stats.count, 10u);
  EXPECT_NEAR(rpe.stats.rmse, 0.1, 1e-12);
  EXPECT_NEAR(rpe.stats.std, 0.0, 1e-12);
  const RpeResult by_two = ComputeRpe(Line(11, 1.0), Line(11, 1.1), {2.0});
  EXPECT_EQ(by_two.stats.count, 5u);
  EXPECT_NEAR(by_two.stats.mean, 0.2, 1e-12);
  EXPECT_THROW(ComputeRpe(Line(5, 1.0), Line(5, 1.1), {5.0}), InputError);
  EXPECT_THROW(ComputeRpe(Line(5, 1.0), Line(5, 1.1), {100.0, DeltaUnit::kMeters}), InputError);
  EXPECT_THROW(ComputeRpe(Line(5, 1.0), Line(5, 1.1), {1.5}), std::invalid_argument);
  EXPECT_THROW(ComputeRpe(Line(5, 1.0), Line(5, 1.1), {0.0, DeltaUnit::kMeters}),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Real data.

// ACCEPTANCE. Expected values: evo v1.36.5, `evo_ape kitti KITTI_00_gt.txt
// KITTI_00_ORB.txt -a`, as quoted in data/trajectories/README.md (6 decimals).
TEST(TrajectoryMetrics, KittiApeMatchesEvo) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  const Trajectory gt = ReadKittiTrajectory(kTrajectories + "KITTI_00_gt.txt");
  const Trajectory orb = ReadKittiTrajectory(kTrajectories + "KITTI_00_ORB.txt");
  const ApeResult ape = ComputeApe(gt, orb, Alignment::kSE3);
  EXPECT_EQ(ape.stats.count, 4541u);
  EXPECT_NEAR(ape.stats.rmse, 1.303450, 1e-6);
  EXPECT_NEAR(ape.stats.mean, 1.156997, 1e-6);
  EXPECT_NEAR(ape.stats.median, 1.065625, 1e-6);
  EXPECT_NEAR(ape.stats.std, 0.600282, 1e-6);
  EXPECT_NEAR(ape.stats.min, 0.069313, 1e-6);
  EXPECT_NEAR(ape.stats.max, 3.587949, 1e-6);
  EXPECT_NEAR(ape.rmse_percent, 100.0 * ape.stats.rmse / ape.path_length_m, 1e-12);
  EXPECT_NEAR(ape.path_length_m, PathLength(gt), 1e-9);
}

// KITTI Sim(3) APE and RPE over 100 m (a common evo_rpe use) against the
// independent reference above.
TEST(TrajectoryMetrics, KittiSim3ApeAndRpeMatchReference) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  const Trajectory gt = ReadKittiTrajectory(kTrajectories + "KITTI_00_gt.txt");
  const Trajectory est = ReadKittiTrajectory(kTrajectories + "KITTI_00_SPTAM.txt");
  const std::vector<size_t> ids = AllIds(gt.size());
  const Similarity sim3 = HornAlignment(Positions(est, ids), Positions(gt, ids), true);
  const ApeResult ape = ComputeApe(gt, est, Alignment::kSim3);
  EXPECT_NEAR(ape.alignment.scale, sim3.c, 1e-12);
  const std::vector<double> ape_errors =
      ReferenceApeErrors(Positions(gt, ids), Positions(est, ids), sim3);
  ExpectStatsNear(ape.stats, ReferenceStatistics(ape_errors), 1e-9);
  const RpeResult rpe = ComputeRpe(gt, est, {100.0, DeltaUnit::kMeters, Alignment::kNone});
  ExpectStatsNear(rpe.stats,
                  ReferenceStatistics(ReferenceRpeErrors(Matrices(gt, ids), Matrices(est, ids),
                                                         Similarity(), 100.0, true)),
                  1e-9);
  EXPECT_GT(rpe.stats.count, 30u);  // 3.7 km of path in steps of about 100 m
}

// TUM fr2/desk with ORB-SLAM, SE(3)-aligned APE. Expected values: the console
// output of evo_ape that evo's author posted in MichaelGrupp/evo issue #8
// (2017-12-25). The issue does not name the files, but they are evo's test
// data, this pair: all seven printed statistics agree to their 6 decimals, and
// sse / rmse^2 = 0.143305 / 0.008119^2 = 2174 is the number of associated
// pairs. The reference has one repeated timestamp (line 10863).
TEST(TrajectoryMetrics, TumFr2DeskApeMatchesEvoOutput) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  const Trajectory gt = ReadTumTrajectory(kTrajectories + "fr2_desk_groundtruth.txt");
  const Trajectory est = ReadTumTrajectory(kTrajectories + "fr2_desk_ORB.txt");
  const std::vector<IndexPair> pairs = AssociateByTime(gt, est, 0.01);
  ASSERT_EQ(pairs.size(), 2174u);
  const TrajectoryPair paired = SelectPairs(gt, est, pairs);
  const ApeResult ape = ComputeApe(paired.ref, paired.est, Alignment::kSE3);
  EXPECT_NEAR(ape.stats.max, 0.024300, 1e-6);
  EXPECT_NEAR(ape.stats.mean, 0.007492, 1e-6);
  EXPECT_NEAR(ape.stats.median, 0.007415, 1e-6);
  EXPECT_NEAR(ape.stats.min, 0.000350, 1e-6);
  EXPECT_NEAR(ape.stats.rmse, 0.008119, 1e-6);
  EXPECT_NEAR(ape.stats.sse, 0.143305, 1e-6);
  EXPECT_NEAR(ape.stats.std, 0.003129, 1e-6);

  // The same from the independent reference, to 1e-9.
  const ReferencePairs expected = BruteForceAssociation(gt, est, 0.01);
  ASSERT_EQ(expected.ref.size(), pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) {
    ASSERT_EQ(pairs[k].ref, expected.ref[k]);
    ASSERT_EQ(pairs[k].est, expected.est[k]);
  }
  const auto ref_p = Positions(gt, expected.ref), est_p = Positions(est, expected.est);
  const Similarity se3 = HornAlignment(est_p, ref_p, /*with_scale=*/false);
  ExpectStatsNear(ape.stats, ReferenceStatistics(ReferenceApeErrors(ref_p, est_p, se3)), 1e-9);
}

struct TumCase {
  const char* gt;
  const char* est;
};

// Association, SE(3) and Sim(3) APE, and RPE in frames and metres on every TUM
// pair, against the independent reference (no evo figures exist for these).
TEST(TrajectoryMetrics, TumApeAndRpeMatchReference) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  const TumCase cases[] = {
      {"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam.txt"},
      {"freiburg1_xyz-groundtruth.txt", "freiburg1_xyz-rgbdslam_drift.txt"},
      {"fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt"},
  };
  for (const TumCase& c : cases) {
    SCOPED_TRACE(c.est);
    const Trajectory gt = ReadTumTrajectory(kTrajectories + c.gt);
    const Trajectory est = ReadTumTrajectory(kTrajectories + c.est);
    const std::vector<IndexPair> pairs = AssociateByTime(gt, est, 0.01);
    const ReferencePairs expected = BruteForceAssociation(gt, est, 0.01);
    ASSERT_EQ(pairs.size(), expected.ref.size());
    ASSERT_GT(pairs.size(), 700u);
    for (size_t k = 0; k < pairs.size(); ++k) {
      ASSERT_EQ(pairs[k].ref, expected.ref[k]);
      ASSERT_EQ(pairs[k].est, expected.est[k]);
    }
    const TrajectoryPair paired = SelectPairs(gt, est, pairs);
    const auto ref_p = Positions(gt, expected.ref), est_p = Positions(est, expected.est);
    const auto ref_m = Matrices(gt, expected.ref), est_m = Matrices(est, expected.est);

    for (const bool with_scale : {false, true}) {
      SCOPED_TRACE(with_scale ? "sim3" : "se3");
      const Similarity sim = HornAlignment(est_p, ref_p, with_scale);
      const ApeResult ape =
          ComputeApe(paired.ref, paired.est, with_scale ? Alignment::kSim3 : Alignment::kSE3);
      EXPECT_LT((ape.alignment.rotation - sim.R).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_NEAR(ape.alignment.scale, sim.c, 1e-9);
      ExpectStatsNear(ape.stats, ReferenceStatistics(ReferenceApeErrors(ref_p, est_p, sim)), 1e-9);
      double path = 0.0;
      for (size_t k = 1; k < ref_p.size(); ++k) path += (ref_p[k] - ref_p[k - 1]).norm();
      EXPECT_NEAR(ape.path_length_m, path, 1e-9);

      for (const auto& [delta, unit] :
           {std::pair{1.0, DeltaUnit::kFrames}, std::pair{10.0, DeltaUnit::kFrames},
            std::pair{0.5, DeltaUnit::kMeters}}) {
        SCOPED_TRACE(delta);
        const RpeResult rpe = ComputeRpe(
            paired.ref, paired.est,
            {delta, unit, with_scale ? Alignment::kSim3 : Alignment::kNone});
        ExpectStatsNear(rpe.stats,
                        ReferenceStatistics(ReferenceRpeErrors(
                            ref_m, est_m, with_scale ? sim : Similarity(), delta,
                            unit == DeltaUnit::kMeters)),
                        1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace pdlvo
