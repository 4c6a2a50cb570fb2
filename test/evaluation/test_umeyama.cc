#include "evaluation/umeyama.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "common/errors.h"
#include "testing/random_pose.h"

namespace pdlvo {
namespace {

using testing::RandomQuaternion;
using testing::RandomVector3;

Eigen::Matrix3Xd RandomPoints(std::mt19937& rng, int n) {
  Eigen::Matrix3Xd points(3, n);
  for (int i = 0; i < n; ++i) points.col(i) = RandomVector3(rng, 5.0);
  return points;
}

TEST(Umeyama, RecoversRandomSE3Exactly) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d R = RandomQuaternion(rng).toRotationMatrix();
    const Eigen::Vector3d t = RandomVector3(rng, 100.0);
    const Eigen::Matrix3Xd x = RandomPoints(rng, 3 + trial);
    const Eigen::Matrix3Xd y = (R * x).colwise() + t;
    const UmeyamaResult result = UmeyamaAlignment(x, y, /*with_scale=*/false);
    EXPECT_LT((result.rotation - R).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT((result.translation - t).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_EQ(result.scale, 1.0);
  }
}

TEST(Umeyama, RecoversRandomSim3Exactly) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> scales(0.01, 100.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d R = RandomQuaternion(rng).toRotationMatrix();
    const Eigen::Vector3d t = RandomVector3(rng, 100.0);
    const double c = scales(rng);
    const Eigen::Matrix3Xd x = RandomPoints(rng, 10);
    const Eigen::Matrix3Xd y = (c * R * x).colwise() + t;
    const UmeyamaResult result = UmeyamaAlignment(x, y, /*with_scale=*/true);
    EXPECT_LT((result.rotation - R).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT((result.translation - t).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_NEAR(result.scale, c, 1e-9 * c) << trial;
    // Without scale estimation the scale stays 1 and the rotation is still R.
    const UmeyamaResult rigid = UmeyamaAlignment(x, y, /*with_scale=*/false);
    EXPECT_EQ(rigid.scale, 1.0);
    EXPECT_LT((rigid.rotation - R).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
}

// Planar points: the covariance has rank 2, and U V^T of its SVD may be a
// reflection through the plane (which maps the points onto themselves). The
// sign correction of eq. 43 must give the true rotation.
TEST(Umeyama, PlanarPointsGiveTheRotationNotAReflection) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix3Xd x = RandomPoints(rng, 20);
    x.row(2).setZero();
    const Eigen::Matrix3d R = RandomQuaternion(rng).toRotationMatrix();
    const Eigen::Vector3d t = RandomVector3(rng, 10.0);
    const Eigen::Matrix3Xd y = (R * x).colwise() + t;
    const UmeyamaResult result = UmeyamaAlignment(x, y, /*with_scale=*/true);
    EXPECT_LT((result.rotation - R).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_LT((result.translation - t).cwiseAbs().maxCoeff(), 1e-9) << trial;
    EXPECT_NEAR(result.scale, 1.0, 1e-9) << trial;
  }
}

// Mirrored data: y = R0 M x with M = diag(1, 1, -1). Points on the axes with
// spreads 10 > 5 > 0.1 make the centred covariance R0 diag(100, 25, -0.01)/3
// exactly; the best rotation flips the axis of the smallest singular value
// (z, which M flipped already), so the answer is R0 itself, not R0 M.
TEST(Umeyama, MirroredPointsGiveTheBestProperRotation) {
  Eigen::Matrix3Xd x(3, 6);
  x << 10, -10, 0, 0, 0, 0,
       0, 0, 5, -5, 0, 0,
       0, 0, 0, 0, 0.1, -0.1;
  std::mt19937 rng(4);
  const Eigen::Matrix3d R0 = RandomQuaternion(rng).toRotationMatrix();
  const Eigen::Matrix3d M = Eigen::Vector3d(1, 1, -1).asDiagonal();
  const Eigen::Matrix3Xd y = R0 * M * x;
  const UmeyamaResult result = UmeyamaAlignment(x, y, /*with_scale=*/true);
  EXPECT_NEAR(result.rotation.determinant(), 1.0, 1e-12);
  EXPECT_LT((result.rotation - R0).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(result.translation.norm(), 1e-9);
  // trace(D S) / sigma_x = (100 + 25 - 0.01) / (100 + 25 + 0.01).
  EXPECT_NEAR(result.scale, 124.99 / 125.01, 1e-12);
}

TEST(Umeyama, RejectsTooFewOrDegeneratePoints) {
  Eigen::Matrix3Xd two(3, 2);
  two << 0, 1, 0, 0, 0, 0;
  EXPECT_THROW(UmeyamaAlignment(two, two, false), InputError);
  Eigen::Matrix3Xd line(3, 5);
  line << 0, 1, 2, 3, 4,
          0, 2, 4, 6, 8,
          0, 0, 0, 0, 0;
  EXPECT_THROW(UmeyamaAlignment(line, line, false), InputError);
  Eigen::Matrix3Xd same(3, 4);
  same.setOnes();
  EXPECT_THROW(UmeyamaAlignment(same, same, true), InputError);
  EXPECT_THROW(UmeyamaAlignment(Eigen::Matrix3Xd::Random(3, 4), Eigen::Matrix3Xd::Random(3, 5),
                                false),
               std::invalid_argument);
}

// AlignPositions + TransformTrajectory map an estimate that differs from the
// reference by a similarity back onto it, poses included (evo scales the
// positions first, then left-multiplies by [R|t]).
TEST(Umeyama, AlignsTrajectoryOntoReference) {
  std::mt19937 rng(5);
  Trajectory ref;
  for (int i = 0; i < 30; ++i) ref.push_back({0.1 * i, testing::RandomPose(rng, 20.0)});
  const Eigen::Matrix3d R = RandomQuaternion(rng).toRotationMatrix();
  const Eigen::Vector3d t = RandomVector3(rng, 50.0);
  const double c = 0.37;
  // est = inverse similarity of ref: R_est = R^T R_ref, p_est = R^T (p_ref - t) / c.
  Trajectory est = ref;
  for (StampedPose& pose : est) {
    pose.T_w_b.linear() = R.transpose() * pose.T_w_b.linear();
    pose.T_w_b.translation() = R.transpose() * (pose.T_w_b.translation() - t) / c;
  }
  const UmeyamaResult sim3 = AlignPositions(ref, est, Alignment::kSim3);
  EXPECT_NEAR(sim3.scale, c, 1e-12);
  const Trajectory aligned = TransformTrajectory(est, sim3);
  for (size_t i = 0; i < ref.size(); ++i) {
    EXPECT_LT((aligned[i].T_w_b.matrix() - ref[i].T_w_b.matrix()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(aligned[i].t, ref[i].t);
  }
  const UmeyamaResult none = AlignPositions(ref, est, Alignment::kNone);
  EXPECT_EQ(none.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(none.translation, Eigen::Vector3d::Zero());
  EXPECT_EQ(none.scale, 1.0);
  EXPECT_EQ(AlignPositions(ref, est, Alignment::kSE3).scale, 1.0);
}

}  // namespace
}  // namespace pdlvo
