#include "io/trajectory_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "common/errors.h"
#include "testing/random_pose.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::RandomPose;
using testing::TempDir;

const std::string kTrajectories = PDLVO_SHARED_DIR "/data/trajectories/";

Trajectory RandomTrajectory(std::mt19937& rng, size_t n) {
  Trajectory trajectory;
  for (size_t i = 0; i < n; ++i) {
    // Stamps like the TUM RGB-D ones (1.3e9 s, microsecond digits).
    trajectory.push_back({1305031102.160407 + 0.033331 * static_cast<double>(i),
                          RandomPose(rng, 10.0)});
  }
  return trajectory;
}

// Runs `read` and expects an InputError naming `file` and containing `what`.
void ExpectInputError(const std::function<void()>& read, const std::string& file,
                      const std::string& what) {
  try {
    read();
    ADD_FAILURE() << "no InputError for " << file << " (expected '" << what << "')";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(TrajectoryIo, TumRoundTrip) {
  std::mt19937 rng(1);
  const Trajectory written = RandomTrajectory(rng, 50);
  TempDir dir;
  WriteTumTrajectory(dir.File("a.tum"), written);
  const Trajectory read = ReadTumTrajectory(dir.File("a.tum"));
  ASSERT_EQ(read.size(), written.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].t, written[i].t);  // %.9f is finer than a double at 1e9 s
    EXPECT_EQ(read[i].T_w_b.translation(), written[i].T_w_b.translation());  // %.17g
    EXPECT_LT((read[i].T_w_b.linear() - written[i].T_w_b.linear()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(TrajectoryIo, TumWriterFlushesEveryLine) {
  std::mt19937 rng(2);
  const Trajectory poses = RandomTrajectory(rng, 3);
  TempDir dir;
  TumTrajectoryWriter writer(dir.File("live.tum"));
  for (size_t i = 0; i < poses.size(); ++i) {
    writer.Append(poses[i]);
    // Read while the writer is still open: everything appended is on disk.
    const Trajectory read = ReadTumTrajectory(dir.File("live.tum"));
    ASSERT_EQ(read.size(), i + 1);
    EXPECT_EQ(read.back().t, poses[i].t);
  }
}

TEST(TrajectoryIo, TumWriterPrintsTimeWithNineDecimals) {
  TempDir dir;
  WriteTumTrajectory(dir.File("t.tum"), {{0.5, Eigen::Isometry3d::Identity()}});
  std::ifstream in(dir.File("t.tum"));
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(header[0], '#');
  EXPECT_EQ(line, "0.500000000 0 0 0 0 0 0 1");
}

TEST(TrajectoryIo, KittiRoundTripAndIndexStamps) {
  std::mt19937 rng(3);
  const Trajectory written = RandomTrajectory(rng, 20);
  TempDir dir;
  WriteKittiTrajectory(dir.File("a.txt"), written);
  const Trajectory read = ReadKittiTrajectory(dir.File("a.txt"));
  ASSERT_EQ(read.size(), written.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].t, static_cast<double>(i));
    EXPECT_EQ(read[i].T_w_b.matrix(), written[i].T_w_b.matrix());  // %.17g: bit for bit
  }
}

TEST(TrajectoryIo, SkipsCommentsBlankLinesAndNormalisesQuaternions) {
  TempDir dir;
  // Tabs, CRLF, a '+' sign, an indented comment, and a quaternion of norm
  // 1.0005 (within the 1e-3 tolerance). Equal stamps are accepted.
  dir.Write("c.tum",
            "# header\n\n  # indented comment\n"
            "1.0\t1 2 3 0 0 0 1.0005\r\n"
            "   \n"
            "2.0 +4 5 6 0 0 1 0\n"
            "2.0 4 5 6 0 0 1 0\n");
  const Trajectory read = ReadTumTrajectory(dir.File("c.tum"));
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].t, 1.0);
  EXPECT_EQ(read[0].T_w_b.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_LT((read[0].T_w_b.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_EQ(read[1].T_w_b.translation(), Eigen::Vector3d(4, 5, 6));
  const Eigen::Matrix3d rz180 = Eigen::Vector3d(-1, -1, 1).asDiagonal();
  EXPECT_LT((read[1].T_w_b.linear() - rz180).norm(), 1e-15);
}

TEST(TrajectoryIo, ReadsTheSharedFiles) {
  PDLVO_NEEDS_SHARED_DATA("trajectories");
  const Trajectory kitti = ReadKittiTrajectory(kTrajectories + "KITTI_00_gt.txt");
  ASSERT_EQ(kitti.size(), 4541u);
  EXPECT_EQ(kitti.back().t, 4540.0);
  // The last line of the file ends with "-3.562758e+00 ... 9.696153e+01" (ty, tz).
  EXPECT_EQ(kitti.back().T_w_b.translation().y(), -3.562758e+00);
  EXPECT_EQ(kitti.back().T_w_b.translation().z(), 9.696153e+01);
  // 20960 lines, 3 of them comments.
  EXPECT_EQ(ReadTumTrajectory(kTrajectories + "fr2_desk_groundtruth.txt").size(), 20957u);
  EXPECT_EQ(ReadTumTrajectory(kTrajectories + "freiburg1_xyz-rgbdslam.txt").size(), 788u);
}

struct BadCase {
  const char* name;
  const char* content;
  const char* message;  // a part of the expected message
};

TEST(TrajectoryIo, BadTumInputThrowsNamingFileAndLine) {
  const BadCase cases[] = {
      {"columns.tum", "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", "line 3: expected 8 numbers"},
      {"extra.tum", "1 0 0 0 0 0 0 1 9\n", "line 1: expected 8 numbers"},
      {"text.tum", "1 0 0 abc 0 0 0 1\n", "line 1: column 4 is not a number: 'abc'"},
      {"suffix.tum", "1 0 0 0 0 0 0 1x\n", "line 1: column 8 is not a number"},
      {"comma.tum", "1,5 0 0 0 0 0 0 1\n", "line 1: column 1 is not a number: '1,5'"},
      {"nan.tum", "1 0 nan 0 0 0 0 1\n", "line 1: column 3 is not finite"},
      {"inf.tum", "1 0 0 0 0 0 0 1\n2 -inf 0 0 0 0 0 1\n", "line 2: column 2 is not finite"},
      {"quat.tum", "1 0 0 0 0 0 0 1.01\n", "line 1: quaternion norm"},
      {"zero_quat.tum", "1 0 0 0 0 0 0 0\n", "line 1: quaternion norm 0"},
      {"time.tum", "2 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n", "line 3: timestamp 1 is smaller"},
      {"empty.tum", "# only a comment\n\n", "no poses"},
  };
  TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    dir.Write(c.name, c.content);
    ExpectInputError([&] { ReadTumTrajectory(dir.File(c.name)); }, dir.File(c.name), c.message);
  }
}

TEST(TrajectoryIo, BadKittiInputThrowsNamingFileAndLine) {
  const BadCase cases[] = {
      {"columns.txt", "1 0 0 0 0 1 0 0 0 0 1\n", "line 1: expected 12 numbers"},
      {"text.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 y\n",
       "line 2: column 12 is not a number: 'y'"},
      {"nan.txt", "1 0 0 NaN 0 1 0 0 0 0 1 0\n", "line 1: column 4 is not finite"},
      {"scaled.txt", "2 0 0 0 0 2 0 0 0 0 2 0\n", "line 1: the 3x3 block is not a rotation"},
      {"mirror.txt", "1 0 0 0 0 1 0 0 0 0 -1 0\n", "not a rotation"},
      {"empty.txt", "", "no poses"},
  };
  TempDir dir;
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    dir.Write(c.name, c.content);
    ExpectInputError([&] { ReadKittiTrajectory(dir.File(c.name)); }, dir.File(c.name),
                     c.message);
  }
}

TEST(TrajectoryIo, MissingAndUnwritableFilesThrow) {
  TempDir dir;
  const std::string missing = dir.File("missing.tum");
  ExpectInputError([&] { ReadTumTrajectory(missing); }, missing, "cannot open");
  ExpectInputError([&] { ReadKittiTrajectory(missing); }, missing, "cannot open");
  const std::string unwritable = dir.File("no_such_dir/out.tum");
  ExpectInputError([&] { WriteTumTrajectory(unwritable, {}); }, unwritable, "cannot open");
  ExpectInputError([&] { WriteKittiTrajectory(unwritable, {}); }, unwritable, "cannot open");
  ExpectInputError([&] { TumTrajectoryWriter writer(unwritable); }, unwritable, "cannot open");
}

}  // namespace
}  // namespace pdlvo
