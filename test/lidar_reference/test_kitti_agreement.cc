// The visual odometry against the LiDAR-only reference on the real KITTI
// drive of ../shared/data/kitti_2011_09_26_sfnd (78 frames, no ground truth),
// both run through their tools as docs/datasets.md (KITTI raw) shows.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "io/trajectory_io.h"
#include "testing/flat_json.h"
#include "testing/read_text.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;

const std::string kDrive = PDLVO_SHARED_DIR "/data/kitti_2011_09_26_sfnd";

int RunCommand(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(KittiAgreement, VisualOdometryAgreesWithTheLidarReference) {
  PDLVO_NEEDS_SHARED_DATA("kitti_2011_09_26_sfnd");
  testing::TempDir dir;
  ASSERT_EQ(RunCommand(std::string(PDLVO_BIN_DIR) + "/pdlvo_run --sequence=" + kDrive + " --format=kitti --out=" +
                dir.File("vo") + " > /dev/null 2>&1"),
            0);
  // Both with their defaults, all 78 frames (about 5 s + 50 s on 2 cores).
  ASSERT_EQ(RunCommand(std::string(PDLVO_BIN_DIR) + "/pdlvo_lidar_odometry --sequence=" + kDrive +
                " --format=kitti --out=" + dir.File("lidar.tum") + " > /dev/null 2>&1"),
            0);
  const auto metrics = testing::ParseFlatJson(ReadText(dir.File("vo/metrics.json")));
  EXPECT_EQ(metrics.at("frames"), "78");
  EXPECT_EQ(metrics.at("tracked_frames"), "78");

  const Trajectory lidar = ReadTumTrajectory(dir.File("lidar.tum"));
  const Trajectory visual = ReadTumTrajectory(dir.File("vo/trajectory.tum"));
  ASSERT_EQ(lidar.size(), 78u);
  ASSERT_EQ(visual.size(), 78u);
  const TrajectoryPair pairs = SelectPairs(lidar, visual, AssociateByTime(lidar, visual));
  ASSERT_EQ(pairs.est.size(), 78u);
  const ApeResult ape = ComputeApe(pairs.ref, pairs.est, Alignment::kSE3);
  const double length_ratio = PathLength(visual) / PathLength(lidar);
  std::printf("KITTI 78 frames: visual vs LiDAR APE rmse %.4f m (%.2f%% of %.2f m), max %.4f m, path ratio %.3f\n",
              ape.stats.rmse, ape.rmse_percent, ape.path_length_m, ape.stats.max, length_ratio);
  // Measured: rmse 0.025 m, max 0.053 m, path ratio 0.973. With the scans registered at 0.5 m
  // voxels (--voxel_m=0.5) the constant-velocity guess stands along the road: rmse 0.047 m, max
  // 0.102 m; without leaving out the moving returns (--reject_moving=false) the traffic pulls it:
  // rmse 0.080 m, max 0.237 m. These bounds fail both. Its path stays long from a few millimetres
  // of jitter per frame while the car stands, which the ratio's bounds allow.
  EXPECT_GT(ape.path_length_m, 7.5);
  EXPECT_LT(ape.stats.rmse, 0.035);
  EXPECT_LT(ape.stats.max, 0.08);
  EXPECT_GT(length_ratio, 0.88);
  EXPECT_LT(length_ratio, 1.05);
}

}  // namespace
}  // namespace pdlvo
