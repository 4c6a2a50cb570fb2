#include "problems/tracking_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/sequence.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "synthetic/synthesizer.h"
#include "testing/random_pose.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

const std::string kScenarios = PDLVO_DATA_DIR "/scenarios";

// A rendered synthetic sequence, shared by the tests of one suite.
struct Sequence {
  explicit Sequence(const std::string& scenario, int frames, double scale = 0.5) {
    synthetic::SynthesisOptions options;
    options.frames = frames;
    options.scale = scale;
    synthetic::SynthesizeSequence(synthetic::ReadScenarioYaml(kScenarios + "/" + scenario + ".yaml"), dir.File("seq"),
                                  options);
    reader = std::make_unique<SequenceReader>(dir.File("seq"));
    for (int i = 0; i < frames; ++i) {
      const Frame f = reader->ReadFrame(i);
      pyramids.push_back(BuildPyramids(f.images, PyramidOptions()));
      points.push_back(SelectPoints(f.images, reader->rig(), ProjectScan(f.scan, reader->rig(), {}), {}));
    }
  }
  Eigen::Isometry3d GroundTruth(int keyframe, int frame) const {
    const auto& gt = *reader->ground_truth();
    return gt[frame].T_w_b.inverse() * gt[keyframe].T_w_b;
  }
  testing::TempDir dir;
  std::unique_ptr<SequenceReader> reader;
  std::vector<std::vector<ImagePyramid>> pyramids;
  std::vector<std::vector<DepthPoint>> points;
};

struct Errors {
  double trans_m, rot_deg;
};

Errors ErrorOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  return {d.translation().norm(), SO3Log(Eigen::Matrix3d(d.linear())).norm() * 180.0 / M_PI};
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

const Sequence& Campus() {
  static const Sequence seq("campus_day", 12);
  return seq;
}

TEST(TrackingProblem, CampusFromIdentityIsAccurate) {
  const Sequence& seq = Campus();
  Tracker tracker(seq.reader->rig(), TrackingOptions());
  std::vector<double> trans, rot;
  for (int gap = 1; gap <= 3; ++gap) {
    for (int k = 0; k + gap < 12; k += 2) {
      tracker.SetKeyframe(seq.pyramids[k], seq.points[k]);
      const TrackingResult r = tracker.Track(seq.pyramids[k + gap], Eigen::Isometry3d::Identity());
      EXPECT_TRUE(r.success) << "keyframe " << k << " gap " << gap << ": " << r.failure;
      const Errors e = ErrorOf(r.T_cur_kf, seq.GroundTruth(k, k + gap));
      trans.push_back(e.trans_m);
      rot.push_back(e.rot_deg);
    }
  }
  std::printf("campus_day from identity: median translation error %.4f m, rotation %.4f deg\n", Median(trans), Median(rot));
  EXPECT_LT(Median(trans), 0.01);
  EXPECT_LT(Median(rot), 0.05);
}

// A point's coarse depths (DepthPoint::coarse_depths, footprint_depth.h)
// are what the coarse levels project with: one and a half times the depth at
// every coarse level predicts two thirds of the parallax there, and from the
// ground truth the coarse levels walk away into a minimum the finest level
// (which keeps the point's own depth) does not leave. Measured: the points'
// depths end 3.9 mm off, the wrong coarse depths 0.44 m, failing the verdict
// (explained variance 0.24).
TEST(TrackingProblem, CoarseLevelsProjectWithThePointsCoarseDepths) {
  const Sequence& seq = Campus();
  Tracker tracker(seq.reader->rig(), TrackingOptions());
  const int k = 4, frame = 7;
  const Eigen::Isometry3d truth = seq.GroundTruth(k, frame);
  tracker.SetKeyframe(seq.pyramids[k], seq.points[k]);
  const TrackingResult own = tracker.Track(seq.pyramids[frame], truth);
  std::vector<DepthPoint> far = seq.points[k];
  for (DepthPoint& p : far) p.coarse_depths.fill(1.5 * p.depth);
  tracker.SetKeyframe(seq.pyramids[k], far);
  const TrackingResult coarse_far = tracker.Track(seq.pyramids[frame], truth);
  const double own_error = ErrorOf(own.T_cur_kf, truth).trans_m;
  const double far_error = ErrorOf(coarse_far.T_cur_kf, truth).trans_m;
  std::printf("from the ground truth: %.4f m off with the points' depths; %.4f m off with 1.5x coarse depths (%s)\n",
              own_error, far_error, coarse_far.success ? "tracked" : coarse_far.failure.c_str());
  ASSERT_TRUE(own.success) << own.failure;
  EXPECT_LT(own_error, 0.005);
  EXPECT_TRUE(!coarse_far.success || far_error > 5 * own_error);
}

// With the gradient weight (off by default), tracking from the ground truth
// stays accurate, and it reports its figures in intensity units: at nearly
// the same pose, the weighted and the unweighted track give the same verdict
// figures. (From identity, the weighted track of keyframe 8 ends 8.5 cm off
// in a minimum the verdict accepts, one reason the weight is off in
// tracking.)
TEST(TrackingProblem, GradientWeightKeepsAccuracyAndReportsIntensities) {
  const Sequence& seq = Campus();
  TrackingOptions weighted_options;
  weighted_options.gradient_weight = 50.0;
  Tracker weighted(seq.reader->rig(), weighted_options), unweighted(seq.reader->rig(), TrackingOptions());
  // Nearly the same pose for both: the unweighted track starts where the
  // weighted one ended, and stays within 3 mm of it.
  for (int k = 0; k + 1 < 12; k += 4) {
    weighted.SetKeyframe(seq.pyramids[k], seq.points[k]);
    unweighted.SetKeyframe(seq.pyramids[k], seq.points[k]);
    const TrackingResult w = weighted.Track(seq.pyramids[k + 1], seq.GroundTruth(k, k + 1));
    ASSERT_TRUE(w.success) << "keyframe " << k << ": " << w.failure;
    const Errors e = ErrorOf(w.T_cur_kf, seq.GroundTruth(k, k + 1));
    EXPECT_LT(e.trans_m, 0.01) << "keyframe " << k;
    EXPECT_LT(e.rot_deg, 0.05) << "keyframe " << k;
    const TrackingResult u = unweighted.Track(seq.pyramids[k + 1], w.T_cur_kf);
    ASSERT_TRUE(u.success) << u.failure;
    EXPECT_LT(ErrorOf(u.T_cur_kf, w.T_cur_kf).trans_m, 0.003);
    std::printf("keyframe %d: RMSE weighted track %.3f, unweighted from its pose %.3f; inliers %.3f, %.3f\n", k,
                w.rmse, u.rmse, w.inlier_fraction, u.inlier_fraction);
    EXPECT_NEAR(w.rmse, u.rmse, 0.05 * u.rmse);
    EXPECT_NEAR(w.inlier_fraction, u.inlier_fraction, 0.03);
  }
}

// The per-pair figures (pdlvo_track prints them) are the whole's, split: the
// blocks add up, and the pairs' RMSE and inliers, weighted by their blocks,
// give the frame's.
TEST(TrackingProblem, PairFiguresAddUpToTheWhole) {
  const Sequence& seq = Campus();
  Tracker tracker(seq.reader->rig(), TrackingOptions());
  tracker.SetKeyframe(seq.pyramids[0], seq.points[0]);
  const TrackingResult r = tracker.Track(seq.pyramids[2], Eigen::Isometry3d::Identity());
  ASSERT_TRUE(r.success) << r.failure;
  const int n = seq.reader->rig().num_cameras();
  ASSERT_EQ(r.pair_rmse.rows(), n);
  ASSERT_EQ(r.pair_inlier_fraction.cols(), n);
  double blocks = 0.0, squares = 0.0, inliers = 0.0, same_blocks = 0.0, same_inliers = 0.0;
  int cross_pairs = 0;
  for (int j = 0; j < n; ++j) {
    for (int l = 0; l < n; ++l) {
      const int count = r.pair_residuals(j, l);
      if (count == 0) {
        EXPECT_EQ(r.pair_rmse(j, l), 0.0);
        continue;
      }
      cross_pairs += j != l;
      EXPECT_GT(r.pair_rmse(j, l), 0.0);
      EXPECT_GE(r.pair_inlier_fraction(j, l), 0.0);
      EXPECT_LE(r.pair_inlier_fraction(j, l), 1.0);
      blocks += count;
      squares += count * r.pair_rmse(j, l) * r.pair_rmse(j, l);
      inliers += count * r.pair_inlier_fraction(j, l);
      if (j == l) {
        same_blocks += count;
        same_inliers += count * r.pair_inlier_fraction(j, l);
      }
    }
  }
  EXPECT_GT(cross_pairs, 0);
  EXPECT_EQ(blocks, r.residuals);
  EXPECT_NEAR(std::sqrt(squares / blocks), r.rmse, 1e-9 * r.rmse);
  EXPECT_NEAR(inliers / blocks, r.inlier_fraction, 1e-12);
  ASSERT_GT(same_blocks, 0.0);
  EXPECT_NEAR(same_inliers / same_blocks, r.same_camera_inlier_fraction, 1e-12);
}

// The inlier test passes when either share suffices: all blocks (in fast
// turns a camera sees little of what it saw) or the same-camera ones (on
// real images cross-view blocks compare two cameras' responses). The other
// tests keep their order.
TEST(TrackingProblem, VerdictWantsInliersAmongAllBlocksOrAmongTheSameCameraOnes) {
  const TrackingOptions options;
  TrackingResult good;
  good.levels.resize(1);
  good.residuals = 2000;
  good.rmse = 12.0;
  good.inlier_fraction = 0.8;
  good.same_camera_inlier_fraction = 0.8;
  good.explained_variance = 0.8;
  EXPECT_EQ(TrackingVerdict(good, options), "");
  TrackingResult r = good;
  r.inlier_fraction = 0.636;  // PandaSet, full size, last frame: cross-view blocks at 50%
  r.same_camera_inlier_fraction = 0.69;
  EXPECT_EQ(TrackingVerdict(r, options), "");
  r.inlier_fraction = 0.82;  // fast_turns
  r.same_camera_inlier_fraction = 0.64;
  EXPECT_EQ(TrackingVerdict(r, options), "");
  r.inlier_fraction = 0.6;  // a wrong minimum
  r.same_camera_inlier_fraction = 0.62;
  EXPECT_NE(TrackingVerdict(r, options).find("too few inliers"), std::string::npos);
  r = good;
  r.rmse = 25.0;
  EXPECT_NE(TrackingVerdict(r, options).find("RMSE"), std::string::npos);
  r = good;
  r.residuals = 10;
  EXPECT_NE(TrackingVerdict(r, options).find("too few residuals"), std::string::npos);
  r = good;
  r.levels[0].level = 1;  // the finest level was never reached
  EXPECT_NE(TrackingVerdict(r, options).find("too few residuals"), std::string::npos);
  r = good;
  r.explained_variance = 0.1;
  EXPECT_NE(TrackingVerdict(r, options).find("explain"), std::string::npos);
}

// The square-root batch hands Ceres the same cost, gradient and Gauss-Newton
// matrix as one block per observation: the same iterations, the same result
// (up to rounding), for the default loss and one with rho'' > 0 regions.
TEST(TrackingProblem, SquareRootBatchTracksLikeOneBlockPerObservation) {
  const Sequence& seq = Campus();
  for (const std::string loss : {"huber", "cauchy"}) {
    TrackingOptions batched, per_block;
    batched.loss = per_block.loss = loss;
    per_block.square_root_batch = false;
    Tracker a(seq.reader->rig(), batched), b(seq.reader->rig(), per_block);
    a.SetKeyframe(seq.pyramids[2], seq.points[2]);
    b.SetKeyframe(seq.pyramids[2], seq.points[2]);
    const TrackingResult ra = a.Track(seq.pyramids[4], Eigen::Isometry3d::Identity());
    const TrackingResult rb = b.Track(seq.pyramids[4], Eigen::Isometry3d::Identity());
    ASSERT_TRUE(ra.success && rb.success) << loss;
    EXPECT_EQ(ra.iterations, rb.iterations) << loss;
    EXPECT_EQ(ra.residuals, rb.residuals) << loss;
    const Errors d = ErrorOf(ra.T_cur_kf, rb.T_cur_kf);
    EXPECT_LT(d.trans_m, 1e-6) << loss;
    EXPECT_LT(d.rot_deg, 1e-5) << loss;
  }
}

TEST(TrackingProblem, ConvergesFromPerturbedGroundTruth) {
  const Sequence& seq = Campus();
  Tracker tracker(seq.reader->rig(), TrackingOptions());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.0, 5.0), length(0.0, 0.3);
  int converged = 0, trials = 0;
  for (int k = 0; k + 1 < 12; k += 2) {
    tracker.SetKeyframe(seq.pyramids[k], seq.points[k]);
    const Eigen::Isometry3d truth = seq.GroundTruth(k, k + 1);
    // The optimum of this pair: where tracking from the truth ends.
    const Eigen::Isometry3d optimum = tracker.Track(seq.pyramids[k + 1], truth).T_cur_kf;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Isometry3d delta = MakeIsometry(
          SO3ExpQuaternion(angle(rng) * M_PI / 180.0 * testing::RandomVector3(rng, 1.0).normalized()),
          length(rng) * testing::RandomVector3(rng, 1.0).normalized());
      const TrackingResult r = tracker.Track(seq.pyramids[k + 1], truth * delta);
      const Errors e = ErrorOf(r.T_cur_kf, truth);
      const Errors to_optimum = ErrorOf(r.T_cur_kf, optimum);
      ++trials;
      // Converged: the optimum reached (2 mm, 0.01 degrees), and it is accurate (1 cm, 0.1 degrees).
      if (r.success && to_optimum.trans_m < 0.002 && to_optimum.rot_deg < 0.01 && e.trans_m < 0.01 && e.rot_deg < 0.1) {
        ++converged;
      } else {
        std::printf("  not converged: keyframe %d, start %.2f deg %.3f m -> %.4f m %.4f deg (%s)\n", k,
                    SO3Log(Eigen::Matrix3d(delta.linear())).norm() * 180 / M_PI, delta.translation().norm(), e.trans_m,
                    e.rot_deg, r.success ? "success" : r.failure.c_str());
      }
    }
  }
  std::printf("converged from up to 5 deg / 0.3 m: %d of %d\n", converged, trials);
  EXPECT_GE(converged, 0.95 * trials);
}

TEST(TrackingProblem, LevelTimesSplitIntoTheirPhases) {
  const Sequence& seq = Campus();
  Tracker tracker(seq.reader->rig(), TrackingOptions{});
  tracker.SetKeyframe(seq.pyramids[2], seq.points[2]);
  const TrackingResult r = tracker.Track(seq.pyramids[3], Eigen::Isometry3d::Identity());
  ASSERT_TRUE(r.success) << r.failure;
  for (const TrackingLevelStats& l : r.levels) {
    const double phases =
        l.select_ms + l.brightness_ms + l.build_ms + l.evaluate_ms + l.linear_solve_ms + l.solver_other_ms;
    for (double ms : {l.select_ms, l.brightness_ms, l.build_ms, l.evaluate_ms, l.linear_solve_ms})
      EXPECT_GE(ms, 0.0) << "level " << l.level;
    EXPECT_GT(l.evaluate_ms, 0.0) << "level " << l.level;
    EXPECT_GT(l.select_ms, 0.0) << "level " << l.level;
    // The phases are parts of the level's time. How large a part is a timing,
    // which a busy machine moves (a ratio asserted here failed under load):
    // the benchmark reports it.
    EXPECT_LE(phases, l.time_ms + 1e-6) << "level " << l.level;
  }
}

// The coarse levels' RMSE is computed only when asked; asking changes
// nothing else of the track.
TEST(TrackingProblem, CoarseLevelStatisticsOnlyReport) {
  const Sequence& seq = Campus();
  TrackingOptions options;
  Tracker plain(seq.reader->rig(), options);
  options.coarse_level_statistics = true;
  Tracker reporting(seq.reader->rig(), options);
  plain.SetKeyframe(seq.pyramids[2], seq.points[2]);
  reporting.SetKeyframe(seq.pyramids[2], seq.points[2]);
  const TrackingResult a = plain.Track(seq.pyramids[3], Eigen::Isometry3d::Identity());
  const TrackingResult b = reporting.Track(seq.pyramids[3], Eigen::Isometry3d::Identity());
  ASSERT_TRUE(a.success) << a.failure;
  ASSERT_TRUE(b.success) << b.failure;
  EXPECT_EQ(a.T_cur_kf.matrix(), b.T_cur_kf.matrix());
  EXPECT_EQ(a.rmse, b.rmse);
  EXPECT_EQ(a.inlier_fraction, b.inlier_fraction);
  EXPECT_EQ(a.explained_variance, b.explained_variance);
  ASSERT_EQ(a.levels.size(), b.levels.size());
  ASSERT_GT(a.levels.size(), 1u);
  for (std::size_t k = 0; k < a.levels.size(); ++k) {
    EXPECT_EQ(a.levels[k].residuals, b.levels[k].residuals);
    EXPECT_EQ(a.levels[k].iterations, b.levels[k].iterations);
    if (a.levels[k].level == 0) {
      EXPECT_EQ(a.levels[k].rmse, b.levels[k].rmse);
    } else {
      EXPECT_TRUE(std::isnan(a.levels[k].rmse)) << "level " << a.levels[k].level;
      EXPECT_GT(b.levels[k].rmse, 0.0) << "level " << b.levels[k].level;
      EXPECT_LT(b.levels[k].rmse, options.max_rmse) << "level " << b.levels[k].level;
    }
  }
}

// A track that stops before the finest level (too few blocks) still gives
// n x n pair figures, all empty, whatever the coarse levels computed.
TEST(TrackingProblem, ATrackStoppedEarlyKeepsSquareEmptyPairFigures) {
  const Sequence& seq = Campus();
  TrackingOptions options;
  options.min_residuals = 1000000;
  Tracker tracker(seq.reader->rig(), options);
  tracker.SetKeyframe(seq.pyramids[2], seq.points[2]);
  const TrackingResult r = tracker.Track(seq.pyramids[3], Eigen::Isometry3d::Identity());
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("too few residuals"), std::string::npos) << r.failure;
  const int n = seq.reader->rig().num_cameras();
  ASSERT_EQ(r.pair_residuals.rows(), n);
  ASSERT_EQ(r.pair_residuals.cols(), n);
  EXPECT_EQ(r.pair_residuals.sum(), 0);
  EXPECT_EQ(r.pair_rmse.rows(), n);
  EXPECT_EQ(r.pair_inlier_fraction.cols(), n);
}

TEST(TrackingProblem, EveryLossWorks) {
  const Sequence& seq = Campus();
  const Eigen::Isometry3d truth = seq.GroundTruth(2, 3);
  for (const std::string loss : {"huber", "cauchy", "tukey", "soft_l1", "arctan", "trivial"}) {
    TrackingOptions options;
    options.loss = loss;
    Tracker tracker(seq.reader->rig(), options);
    tracker.SetKeyframe(seq.pyramids[2], seq.points[2]);
    const TrackingResult r = tracker.Track(seq.pyramids[3], Eigen::Isometry3d::Identity());
    const Errors e = ErrorOf(r.T_cur_kf, truth);
    std::printf("loss %-8s: success %d, error %.4f m %.4f deg, rmse %.2f, %d iterations\n", loss.c_str(), r.success,
                e.trans_m, e.rot_deg, r.rmse, r.iterations);
    // Measured: 2.9-4.7 mm and 0.017-0.022 deg for every loss.
    EXPECT_TRUE(r.success) << loss << ": " << r.failure;
    EXPECT_LT(e.trans_m, 0.01) << loss;
    EXPECT_LT(e.rot_deg, 0.05) << loss;
  }
}

// Tracks frame k+gap against keyframe k with and without cross-view pairs.
struct Comparison {
  int cross_ok = 0, same_ok = 0, cross_only = 0, trials = 0;
  std::vector<double> cross_err, same_err;
  bool off_diagonal = false;
};

Comparison CompareCrossView(const Sequence& seq, int frames, int gap, const std::vector<int>& cameras_same) {
  Comparison c;
  TrackingOptions cross;
  TrackingOptions same;
  same.cross_view = false;
  same.cameras = cameras_same;
  Tracker tc(seq.reader->rig(), cross), ts(seq.reader->rig(), same);
  for (int k = 0; k + gap < frames; ++k) {
    tc.SetKeyframe(seq.pyramids[k], seq.points[k]);
    ts.SetKeyframe(seq.pyramids[k], seq.points[k]);
    const Eigen::Isometry3d truth = seq.GroundTruth(k, k + gap);
    const TrackingResult rc = tc.Track(seq.pyramids[k + gap], Eigen::Isometry3d::Identity());
    const TrackingResult rs = ts.Track(seq.pyramids[k + gap], Eigen::Isometry3d::Identity());
    const Errors ec = ErrorOf(rc.T_cur_kf, truth), es = ErrorOf(rs.T_cur_kf, truth);
    const bool ok_c = rc.success && ec.trans_m < 0.05 && ec.rot_deg < 0.5;
    const bool ok_s = rs.success && es.trans_m < 0.05 && es.rot_deg < 0.5;
    c.cross_ok += ok_c;
    c.same_ok += ok_s;
    c.cross_only += ok_c && !ok_s;
    ++c.trials;
    c.cross_err.push_back(ec.trans_m);
    c.same_err.push_back(es.trans_m);
    for (int j = 0; j < rc.pair_residuals.rows(); ++j)
      for (int l = 0; l < rc.pair_residuals.cols(); ++l)
        if (j != l && rc.pair_residuals(j, l) > 0) c.off_diagonal = true;
  }
  return c;
}

TEST(TrackingProblem, CrossViewPairsHelpInFastTurns) {
  const Sequence seq("fast_turns", 26);
  for (int gap : {1, 2}) {
    const Comparison c = CompareCrossView(seq, 26, gap, {});
    std::printf("fast_turns gap %d: cross-view ok %d/%d (median err %.4f m), same-view ok %d/%d (median err %.4f m), "
                "cross-view only %d\n",
                gap, c.cross_ok, c.trials, Median(c.cross_err), c.same_ok, c.trials, Median(c.same_err), c.cross_only);
    EXPECT_TRUE(c.off_diagonal);
    EXPECT_GE(c.cross_ok, c.same_ok);
    EXPECT_LE(Median(c.cross_err), Median(c.same_err) + 0.002);
  }
}

TEST(TrackingGuesses, HalfTwiceAndNoStepFollowTheRotatedPredictions) {
  const Eigen::Isometry3d last = MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.02, -0.01, 0.3)),
                                              Eigen::Vector3d(0.4, -0.1, 0.05));
  const Eigen::Isometry3d step = MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.01, 0.0, 0.28)),
                                              Eigen::Vector3d(0.2, 0.03, -0.01));
  const std::vector<Eigen::Isometry3d> around = TrackingGuesses(step * last);
  const std::vector<Eigen::Isometry3d> guesses = TrackingGuesses(last, step);
  ASSERT_EQ(guesses.size(), around.size() + 3);
  for (std::size_t g = 0; g < around.size(); ++g) EXPECT_TRUE(guesses[g].isApprox(around[g], 1e-12)) << g;
  const Eigen::Isometry3d half = guesses[around.size()] * last.inverse();
  EXPECT_TRUE((half * half).isApprox(step, 1e-9));
  EXPECT_LT(SE3Log(half).norm(), SE3Log(step).norm());  // the half step, not another root
  EXPECT_TRUE(guesses[around.size() + 1].isApprox(step * step * last, 1e-12));
  EXPECT_TRUE(guesses[around.size() + 2].isApprox(last, 1e-12));
}

TEST(TrackingGuesses, ExactRepeatsAreLeftOut) {
  const Eigen::Isometry3d step = MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.01, 0.0, 0.28)),
                                              Eigen::Vector3d(0.2, 0.03, -0.01));
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  // After a keyframe the previous frame is the keyframe: "no step" is the
  // second guess already.
  const std::vector<Eigen::Isometry3d> after_keyframe = TrackingGuesses(identity, step);
  ASSERT_EQ(after_keyframe.size(), TrackingGuesses(step).size() + 2);
  EXPECT_TRUE(after_keyframe[1].isApprox(identity, 0.0));
  EXPECT_TRUE(after_keyframe.back().isApprox(step * step, 1e-12));
  // The first frame after the first keyframe (no step measured yet): the
  // identity and its six turns, once each; so too around a prediction of no motion.
  for (const std::vector<Eigen::Isometry3d>& no_motion :
       {TrackingGuesses(identity, identity), TrackingGuesses(identity)}) {
    ASSERT_EQ(no_motion.size(), 7u);
    EXPECT_TRUE(no_motion[0].isApprox(identity, 0.0));
    for (std::size_t g = 1; g < no_motion.size(); ++g)
      EXPECT_NEAR(SO3Log(Eigen::Matrix3d(no_motion[g].linear())).norm(), 0.035, 1e-12) << g;
  }
}

// A turn in place of 12 degrees per frame at full size, tracked as if the
// step before had turned three times as far (a turn that slows down within a
// frame, as in fast_turns): the constant-velocity prediction and the
// rotations around it miss the basin; half the step finds it.
TEST(TrackingProblem, GuessesFollowATurnThatSlowsDown) {
  synthetic::Scenario scenario = synthetic::ReadScenarioYaml(kScenarios + "/fast_turns.yaml");
  ASSERT_EQ(scenario.motion.segments[1].kind, synthetic::MotionSegment::Kind::kTurnInPlace);
  scenario.motion.segments[0].length_m = 0.3;  // the 60 degrees/s turn starts at once
  testing::TempDir dir;
  synthetic::SynthesisOptions options;
  options.frames = 6;
  options.scale = 1.0;  // at half size the coarse levels' basin holds even the prediction
  synthetic::SynthesizeSequence(scenario, dir.File("seq"), options);
  const SequenceReader reader(dir.File("seq"));
  const auto& gt = *reader.ground_truth();
  const int k = 4;
  const Frame keyframe = reader.ReadFrame(k), current = reader.ReadFrame(k + 1);
  const Eigen::Isometry3d truth = gt[k + 1].T_w_b.inverse() * gt[k].T_w_b;
  ASSERT_GT(ErrorOf(Eigen::Isometry3d::Identity(), truth).rot_deg, 10.0);
  Tracker tracker(reader.rig(), TrackingOptions());
  tracker.SetKeyframe(BuildPyramids(keyframe.images, PyramidOptions()),
                      SelectPoints(keyframe.images, reader.rig(), ProjectScan(keyframe.scan, reader.rig(), {}), {}));
  const std::vector<ImagePyramid> pyramids = BuildPyramids(current.images, PyramidOptions());
  // The previous frame at the keyframe, its step three times the true one and
  // 1 degree more: the prediction is 25 degrees off, half the step 7.
  const Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d step = SE3Exp(3.0 * SE3Log(truth)) *
                                 MakeIsometry(SO3ExpQuaternion(Eigen::Vector3d(0.0, 0.0, 0.0175)),
                                              Eigen::Vector3d::Zero());
  const TrackingResult around = tracker.TrackWithGuesses(pyramids, TrackingGuesses(step * last), 12.0);
  const Errors ea = ErrorOf(around.T_cur_kf, truth);
  std::printf("around the prediction: %s, %.3f m %.2f deg\n", around.success ? "ok" : around.failure.c_str(),
              ea.trans_m, ea.rot_deg);
  EXPECT_FALSE(around.success && ea.rot_deg < 0.5);
  const TrackingResult r = tracker.TrackWithGuesses(pyramids, TrackingGuesses(last, step), 12.0);
  const Errors e = ErrorOf(r.T_cur_kf, truth);
  std::printf("with the half step: %s from guess %d, %.4f m %.3f deg\n", r.success ? "ok" : r.failure.c_str(),
              r.guess, e.trans_m, e.rot_deg);
  EXPECT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.guess, static_cast<int>(TrackingGuesses(step * last).size()));  // the half step
  EXPECT_LT(e.trans_m, 0.02);
  EXPECT_LT(e.rot_deg, 0.3);
}

TEST(TrackingProblem, PanoramaSurvivesABlindedFrontCamera) {
  synthetic::Scenario scenario = synthetic::ReadScenarioYaml(kScenarios + "/front_overexposed.yaml");
  const int front = scenario.effects[0].camera;
  scenario.effects[0].first_frame = 0;  // blinded from the start
  testing::TempDir dir;
  synthetic::SynthesisOptions options;
  options.frames = 8;
  options.scale = 0.5;
  synthetic::SynthesizeSequence(scenario, dir.File("seq"), options);
  const SequenceReader reader(dir.File("seq"));
  TrackingOptions all, front_only;
  front_only.cameras = {front};
  Tracker ta(reader.rig(), all), tf(reader.rig(), front_only);
  int all_ok = 0, front_ok = 0, trials = 0;
  const auto& gt = *reader.ground_truth();
  std::vector<std::vector<ImagePyramid>> pyramids;
  std::vector<std::vector<DepthPoint>> points;
  for (int i = 0; i < 8; ++i) {
    const Frame f = reader.ReadFrame(i);
    pyramids.push_back(BuildPyramids(f.images, {}));
    points.push_back(SelectPoints(f.images, reader.rig(), ProjectScan(f.scan, reader.rig(), {}), {}));
  }
  for (int k = 0; k + 1 < 8; ++k) {
    const Eigen::Isometry3d truth = gt[k + 1].T_w_b.inverse() * gt[k].T_w_b;
    ta.SetKeyframe(pyramids[k], points[k]);
    tf.SetKeyframe(pyramids[k], points[k]);
    // As the odometry does: constant velocity, the previous frame's motion.
    const Eigen::Isometry3d prediction = k >= 1 ? gt[k].T_w_b.inverse() * gt[k - 1].T_w_b : Eigen::Isometry3d::Identity();
    const TrackingResult ra = ta.Track(pyramids[k + 1], prediction);
    const TrackingResult rf = tf.Track(pyramids[k + 1], prediction);
    const Errors ea = ErrorOf(ra.T_cur_kf, truth), ef = ErrorOf(rf.T_cur_kf, truth);
    std::printf("  keyframe %d: all cameras %.4f m %.4f deg (%s), front alone %.4f m %.4f deg (%s)\n", k, ea.trans_m,
                ea.rot_deg, ra.success ? "ok" : ra.failure.c_str(), ef.trans_m, ef.rot_deg,
                rf.success ? "ok" : rf.failure.c_str());
    all_ok += ra.success && ea.trans_m < 0.01 && ea.rot_deg < 0.1;
    front_ok += rf.success && ef.trans_m < 0.01 && ef.rot_deg < 0.1;
    ++trials;
  }
  std::printf("front camera blinded: all cameras ok %d/%d, front camera alone ok %d/%d\n", all_ok, trials, front_ok,
              trials);
  // Gap 2 from identity falls into wrong minima here (parked cars with
  // horizontally smeared paint alongside). The verdict calls one of them lost
  // (RMSE 22.1); two others (0.57 m and 0.24 m off, RMSE 16.5-16.9, 68-70%
  // inliers, while good tracks of this sequence end at RMSE 10-11) fit too
  // well for it, as hard good tracks end as low as 69%
  // (CampusFromIdentityIsAccurate). Before the brightness was estimated
  // ahead of the outlier test one of them passed. What keeps such a minimum
  // out of the odometry is its guesses: the constant-velocity prediction
  // comes first, identity second, and the lowest RMSE wins unless the first
  // is good.
  int false_successes = 0, failures = 0, wrong_choices = 0;
  for (int k = 0; k + 2 < 8; ++k) {
    ta.SetKeyframe(pyramids[k], points[k]);
    const Eigen::Isometry3d truth = gt[k + 2].T_w_b.inverse() * gt[k].T_w_b;
    const TrackingResult r = ta.Track(pyramids[k + 2], Eigen::Isometry3d::Identity());
    const Errors e = ErrorOf(r.T_cur_kf, truth);
    std::printf("  gap 2 from keyframe %d: %.4f m %.4f deg, rmse %.2f, inliers %.2f, explained %.2f (%s)\n", k,
                e.trans_m, e.rot_deg, r.rmse, r.inlier_fraction, r.explained_variance,
                r.success ? "ok" : r.failure.c_str());
    false_successes += r.success && (e.trans_m > 0.05 || e.rot_deg > 0.5);
    failures += !r.success;
    if (k < 2) continue;
    const Eigen::Isometry3d prediction = gt[k].T_w_b.inverse() * gt[k - 2].T_w_b;  // the previous 2 frames' motion
    const TrackingResult chosen = ta.TrackWithGuesses(pyramids[k + 2], TrackingGuesses(prediction), 1.3 * 11.0);
    const Errors ec = ErrorOf(chosen.T_cur_kf, truth);
    wrong_choices += !chosen.success || ec.trans_m > 0.05 || ec.rot_deg > 0.5;
  }
  std::printf("gap 2 from identity: %d failures reported, %d false successes; from the guesses %d wrong\n", failures,
              false_successes, wrong_choices);
  EXPECT_GE(failures, 1);
  EXPECT_LE(false_successes, 2);
  EXPECT_EQ(wrong_choices, 0);
  EXPECT_EQ(all_ok, trials);
  EXPECT_LE(front_ok, trials / 2);
}

}  // namespace
}  // namespace pdlvo
