#include "lidar_reference/lidar_odometry.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "io/sequence.h"
#include "io/trajectory_io.h"
#include "synthetic/synthesizer.h"
#include "testing/read_text.h"
#include "testing/rendered_sequence.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;

constexpr int kFrames = 60;

// campus_day (HDL-32E), 60 frames (17 m) as the README's default run, rendered
// at quarter size: the LiDAR sweeps do not depend on the image size, and the
// small images keep the rendering short. (The world is laid out around the
// frames rendered: a 30-frame campus has fewer structures across the path.)
struct Rendered : testing::RenderedSequence {
  explicit Rendered(int frames) : RenderedSequence("campus_day", frames, 0.25) {}
};

const Rendered& Campus() {
  static const Rendered rendered(kFrames);
  return rendered;
}

// 6 frames, for the tests that need a sequence but not its length (ctest runs
// every test in its own process, so each renders what it uses).
const Rendered& ShortCampus() {
  static const Rendered rendered(6);
  return rendered;
}

Trajectory RunOdometry(const LidarOdometryOptions& options, int frames) {
  const SequenceReader& reader = frames <= 6 ? *ShortCampus().reader : *Campus().reader;
  LidarOdometry odometry(reader.rig().T_body_lidar, options);
  Trajectory estimate;
  for (int i = 0; i < frames; ++i) {
    const Frame frame = reader.ReadFrame(i);
    estimate.push_back({frame.timestamp, odometry.Process(frame.scan, frame.timestamp).T_w_b});
  }
  return estimate;
}

ApeResult Ate(const Trajectory& estimate) {
  const Trajectory& gt = *Campus().reader->ground_truth();
  const TrajectoryPair pairs = SelectPairs(gt, estimate, AssociateByTime(gt, estimate));
  EXPECT_EQ(pairs.est.size(), estimate.size());
  return ComputeApe(pairs.ref, pairs.est, Alignment::kSE3);
}

TEST(LidarOdometry, GicpFollowsTheGroundTruthOnCampusDay) {
  const Trajectory estimate = RunOdometry(LidarOdometryOptions(), kFrames);
  const ApeResult ape = Ate(estimate);
  std::printf("gicp, campus_day %d frames: ATE %.4f m (%.3f%% of %.2f m), max %.4f m\n", kFrames, ape.stats.rmse,
              ape.rmse_percent, ape.path_length_m, ape.stats.max);
  EXPECT_GT(ape.path_length_m, 15.0);
  // Measured 2.1 mm (0.012% of 17.25 m), against 13 mm for the visual odometry on the same
  // sequence. 1 cm leaves a factor 5 and still fails a registration that lost the surfaces'
  // fit (the voxels are 50 cm; drift from a biased or degenerate match grows past it in metres).
  EXPECT_LT(ape.stats.rmse, 0.01);
  EXPECT_NEAR(PathLength(estimate) / ape.path_length_m, 1.0, 0.01);
  // The first pose is the world origin by definition.
  EXPECT_TRUE(estimate.front().T_w_b.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(LidarOdometry, NdtFollowsTheGroundTruthOnCampusDay) {
  LidarOdometryOptions options;
  options.method = RegistrationMethod::kNdt;
  const ApeResult ape = Ate(RunOdometry(options, kFrames));
  std::printf("ndt, campus_day %d frames: ATE %.4f m (%.3f%% of %.2f m)\n", kFrames, ape.stats.rmse,
              ape.rmse_percent, ape.path_length_m);
  // Measured 3.5 cm: NDT's 1 m cells fit the surfaces more coarsely than GICP's covariances.
  EXPECT_LT(ape.stats.rmse, 0.07);
}

// Frame 10's scan, then the same scan seen from a body moved by a known
// motion: registration must find that motion (no degeneracy, no sampling bias).
// (NDT is not asked to: from identity it stays 0.38 m off this motion; it
// needs the constant-velocity guess of a sequence.)
void ExpectRecoversKnownMotion(RegistrationMethod method) {
  const SequenceReader& reader = *Campus().reader;
  const LidarScan scan = reader.ReadFrame(10).scan;
  const Eigen::Isometry3d T_body_lidar = reader.rig().T_body_lidar;
  Eigen::Isometry3d T_b0_b1 = Eigen::Isometry3d::Identity();
  T_b0_b1.linear() = Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_b0_b1.translation() = Eigen::Vector3d(0.3, 0.1, 0.0);
  // A point p_l0 seen from the moved LiDAR: p_l1 = T_l_b T_b1_b0 T_b_l p_l0.
  const Eigen::Isometry3f T_l1_l0 = (T_body_lidar.inverse() * T_b0_b1.inverse() * T_body_lidar).cast<float>();
  LidarScan moved = scan;
  for (pcl::PointXYZI& p : moved.points.points) p.getVector3fMap() = T_l1_l0 * p.getVector3fMap();
  LidarOdometryOptions options;
  options.method = method;
  LidarOdometry odometry(T_body_lidar, options);
  odometry.Process(scan, 0.0);
  const LidarFrameResult r = odometry.Process(moved, 0.1);
  const Eigen::Isometry3d error = T_b0_b1.inverse() * r.T_w_b;
  EXPECT_LT(error.translation().norm(), 0.01) << r.T_w_b.matrix();
  EXPECT_LT(Eigen::AngleAxisd(error.rotation()).angle(), 0.1 * M_PI / 180.0);
}

TEST(LidarOdometry, GicpRecoversAKnownMotion) { ExpectRecoversKnownMotion(RegistrationMethod::kGicp); }

// `scan` with ten people-sized boxes (0.6 x 0.6 x 1.8 m, their surfaces
// sampled every 5 cm) on a circle of 6 m around the LiDAR, each moved
// `walked_m` along the circle.
LidarScan WithPedestrians(const LidarScan& scan, double walked_m) {
  LidarScan out = scan;
  for (int k = 0; k < 10; ++k) {
    const double angle = 2.0 * M_PI * k / 10.0 + walked_m / 6.0;
    const Eigen::Vector3d centre(6.0 * std::cos(angle), 6.0 * std::sin(angle), -0.5);
    for (double u = -0.3; u <= 0.3; u += 0.05)
      for (double z = -0.9; z <= 0.9; z += 0.05)
        for (const Eigen::Vector3d& offset : {Eigen::Vector3d(u, -0.3, z), Eigen::Vector3d(u, 0.3, z),
                                              Eigen::Vector3d(-0.3, u, z), Eigen::Vector3d(0.3, u, z)}) {
          pcl::PointXYZI p;
          p.getVector3fMap() = (centre + offset).cast<float>();
          p.intensity = 0.0f;
          out.points.push_back(p);
          if (out.has_time()) out.time.push_back(0.0f);
        }
  }
  return out;
}

// The LiDAR stands still while people walk 1 m: their returns are not
// registered (the static world's are, all of them), and the pose stays.
TEST(LidarOdometry, ReturnsThatMovedSinceTheKeyframeAreLeftOut) {
  const SequenceReader& reader = *ShortCampus().reader;
  const LidarScan scan = reader.ReadFrame(0).scan;
  LidarOdometry quiet(reader.rig().T_body_lidar, LidarOdometryOptions());
  quiet.Process(scan, 0.0);
  const LidarFrameResult still = quiet.Process(scan, 0.1);
  EXPECT_EQ(still.registered_points, still.scan_points);

  LidarOdometry busy(reader.rig().T_body_lidar, LidarOdometryOptions());
  busy.Process(WithPedestrians(scan, 0.0), 0.0);
  const LidarFrameResult walked = busy.Process(WithPedestrians(scan, 1.0), 0.1);
  std::printf("scan voxels %d alone, %d with the people, %d of them registered\n", still.scan_points,
              walked.scan_points, walked.registered_points);
  EXPECT_GT(walked.scan_points, still.scan_points + 100);  // the people are there
  EXPECT_NEAR(walked.registered_points, still.scan_points, 0.01 * still.scan_points);
  EXPECT_LT(walked.T_w_b.translation().norm(), 0.005);

  LidarOdometryOptions keep_all;
  keep_all.reject_moving = false;
  LidarOdometry unfiltered(reader.rig().T_body_lidar, keep_all);
  unfiltered.Process(WithPedestrians(scan, 0.0), 0.0);
  EXPECT_EQ(unfiltered.Process(WithPedestrians(scan, 1.0), 0.1).registered_points, walked.scan_points);
}

TEST(LidarOdometry, IsDeterministic) {
  const Trajectory a = RunOdometry(LidarOdometryOptions(), 6), b = RunOdometry(LidarOdometryOptions(), 6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].T_w_b.matrix(), b[i].T_w_b.matrix()) << i;
}

TEST(LidarOdometry, RejectsBadOptionsAndEmptyScans) {
  LidarOdometryOptions options;
  options.voxel_m = 0.0;
  EXPECT_THROW(LidarOdometry(Eigen::Isometry3d::Identity(), options), InputError);
  options = LidarOdometryOptions();
  options.map_keyframes = 0;
  EXPECT_THROW(LidarOdometry(Eigen::Isometry3d::Identity(), options), InputError);
  EXPECT_THROW(ParseRegistrationMethod("icp", "--method"), InputError);
  LidarOdometry odometry(Eigen::Isometry3d::Identity(), LidarOdometryOptions());
  EXPECT_THROW(odometry.Process(LidarScan(), 0.0), InputError);
}

int RunTool(const testing::TempDir& dir, const std::string& args) {
  const std::string command = std::string(PDLVO_BIN_DIR) + "/pdlvo_lidar_odometry " + args + " >'" +
                              dir.File("stdout") + "' 2>'" + dir.File("stderr") + "'";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(LidarOdometryTool, WritesTheTrajectoryAndTheAte) {
  testing::TempDir dir;
  ASSERT_EQ(RunTool(dir, "--sequence=" + ShortCampus().dir.File("seq") + " --max_frames=5 --out=" + dir.File("l.tum")),
            0)
      << ReadText(dir.File("stderr"));
  const Trajectory written = ReadTumTrajectory(dir.File("l.tum"));
  ASSERT_EQ(written.size(), 5u);
  EXPECT_DOUBLE_EQ(written[4].t, ShortCampus().reader->stamps()[4].timestamp);
  EXPECT_NE(ReadText(dir.File("stdout")).find("ATE (SE(3) aligned)"), std::string::npos);
  EXPECT_NE(ReadText(dir.File("stderr")).find("\rpdlvo_lidar_odometry: frame 5/5"), std::string::npos);
}

TEST(LidarOdometryTool, BadInputIsOneLineAndExitOne) {
  testing::TempDir dir;
  EXPECT_EQ(RunTool(dir, "--sequence=" + ShortCampus().dir.File("seq") + " --method=icp --out=" + dir.File("l.tum")), 1);
  EXPECT_EQ(ReadText(dir.File("stderr")),
            "pdlvo_lidar_odometry: error: --method must be 'gicp' or 'ndt', got 'icp'\n");
  EXPECT_EQ(RunTool(dir, "--sequence=" + dir.File("nothing") + " --out=" + dir.File("l.tum")), 1);
  const std::string err = ReadText(dir.File("stderr"));
  EXPECT_NE(err.find(dir.File("nothing")), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace pdlvo
