// The run as pdlvo_run drives it: reading ahead, the mapping thread, the
// outputs, and that the one-thread order repeats bit for bit.
#include "odometry/run_session.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "io/trajectory_io.h"
#include "odometry/frame_read_ahead.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"
#include "odometry/mapper.h"
#include "testing/flat_json.h"
#include "testing/random_pose.h"
#include "testing/read_text.h"
#include "testing/rendered_sequence.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ReadText;

constexpr int kFrames = 16;

// campus_day, kFrames frames at half size, rendered once for all tests.
const SequenceReader& Sequence() {
  static const testing::RenderedSequence rendered("campus_day", kFrames, 0.5);
  return *rendered.reader;
}

// A dataset whose frames are only their index and time, counting the reads;
// frame `failing` raises (not a per-frame fault: e.g. the folder went away).
class CountingDataset : public Dataset {
 public:
  CountingDataset(int frames, int failing) : failing_(failing) {
    for (int i = 0; i < frames; ++i) stamps_.push_back({i, 0.1 * i});
  }
  const std::string& dir() const override { return dir_; }
  const Rig& rig() const override { return rig_; }
  const std::vector<FrameStamp>& stamps() const override { return stamps_; }
  const std::optional<Trajectory>& ground_truth() const override { return ground_truth_; }
  Frame ReadFrameTolerant(int i) const override {
    ++reads;
    if (i == failing_) throw FileError("frame " + std::to_string(i), "gone");
    Frame frame;
    frame.index = stamps_[i].index;
    frame.timestamp = stamps_[i].timestamp;
    return frame;
  }
  std::string Description() const override { return "counting"; }
  mutable std::atomic<int> reads{0};

 private:
  int failing_;
  std::string dir_ = "counting";
  Rig rig_;
  std::vector<FrameStamp> stamps_;
  std::optional<Trajectory> ground_truth_;
};

TEST(FrameReadAhead, GivesTheFramesInOrderAndStaysWithinItsDepth) {
  for (int depth : {0, 1, 3}) {
    CountingDataset dataset(20, -1);
    FrameReadAhead frames(dataset, 5, 17, depth);
    int expected = 5;
    while (std::optional<ReadFrame> read = frames.Next()) {
      EXPECT_EQ(read->frame.index, expected);
      EXPECT_DOUBLE_EQ(read->frame.timestamp, 0.1 * expected);
      // Taken so far, plus at most `depth` waiting and one being read.
      EXPECT_LE(dataset.reads.load(), expected - 5 + 1 + depth + 1) << "depth " << depth;
      ++expected;
    }
    EXPECT_EQ(expected, 17) << "depth " << depth;
    EXPECT_EQ(dataset.reads.load(), 12);
    EXPECT_FALSE(frames.Next());
  }
}

TEST(FrameReadAhead, AReaderErrorReachesTheCallerAfterTheFramesBeforeIt) {
  for (int depth : {0, 2}) {
    CountingDataset dataset(10, 4);
    FrameReadAhead frames(dataset, 0, 10, depth);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(frames.Next()->frame.index, i);
    EXPECT_THROW(frames.Next(), InputError) << "depth " << depth;
  }
}

TEST(FrameReadAhead, StoppingEarlyLeavesNoReaderBehind) {
  CountingDataset dataset(1000, -1);
  {
    FrameReadAhead frames(dataset, 0, 1000, 2);
    EXPECT_EQ(frames.Next()->frame.index, 0);
  }
  const int reads = dataset.reads.load();
  EXPECT_LE(reads, 4);
}

TEST(FrameReadAhead, ReadsTheSameFramesAsTheDataset) {
  const SequenceReader& reader = Sequence();
  FrameReadAhead frames(reader, 0, 3, 2);
  for (int i = 0; i < 3; ++i) {
    const std::optional<ReadFrame> read = frames.Next();
    const Frame direct = reader.ReadFrameTolerant(i);
    ASSERT_TRUE(read);
    EXPECT_EQ(read->frame.timestamp, direct.timestamp);
    ASSERT_EQ(read->frame.images.size(), direct.images.size());
    for (std::size_t c = 0; c < direct.images.size(); ++c)
      EXPECT_EQ(cv::norm(read->frame.images[c], direct.images[c], cv::NORM_INF), 0.0);
    EXPECT_EQ(read->frame.scan.size(), direct.scan.size());
    EXPECT_GT(read->read_ms, 0.0);
  }
}

// Keyframes at frames 0, 2, ..., 14, ground truth perturbed (the first exact).
std::vector<WindowKeyframe> PerturbedKeyframes() {
  const SequenceReader& reader = Sequence();
  std::mt19937 rng(7);
  std::vector<WindowKeyframe> keyframes;
  for (int i = 0; i < kFrames; i += 2) {
    const Frame f = reader.ReadFrame(i);
    WindowKeyframe k;
    k.id = i;
    Eigen::Isometry3d T = (*reader.ground_truth())[i].T_w_b;
    if (i > 0)
      T = T * MakeIsometry(SO3ExpQuaternion(0.3 * M_PI / 180 * testing::RandomVector3(rng, 1.0).normalized()),
                           0.02 * testing::RandomVector3(rng, 1.0).normalized());
    k.T_w_b = PoseToVector(T);
    k.pyramids = BuildPyramids(f.images, {});
    SelectionOptions selection;
    selection.target_total = 600;
    k.points = SelectPoints(f.images, reader.rig(), ProjectScan(f.scan, reader.rig(), {}), selection);
    keyframes.push_back(std::move(k));
  }
  return keyframes;
}

TEST(Mapper, ItsOwnThreadDoesTheSameWorkAsInline) {
  const std::vector<WindowKeyframe> keyframes = PerturbedKeyframes();
  WindowBAOptions options;
  options.max_levels = 1;
  options.iterations_per_level = 5;
  constexpr int kWindow = 4;
  MappingUpdate inline_update, threaded_update;
  std::vector<double> inline_ms;
  {
    Mapper mapper(Sequence().rig(), options, kWindow, false);
    for (const WindowKeyframe& k : keyframes) {
      mapper.Submit(k, false);
      // Inline, each keyframe is done when Submit returns.
      const MappingUpdate update = mapper.TakeUpdate();
      EXPECT_EQ(update.keyframes_done, 1);
      EXPECT_LE(static_cast<int>(update.window_ids.size()), kWindow);
      for (const auto& [id, pose] : update.poses) inline_update.poses[id] = pose;
      inline_update.window_ids = update.window_ids;
    }
  }
  {
    Mapper mapper(Sequence().rig(), options, kWindow, true);
    for (const WindowKeyframe& k : keyframes) mapper.Submit(k, false);
    mapper.WaitUntilIdle();
    threaded_update = mapper.TakeUpdate();
    EXPECT_EQ(threaded_update.keyframes_done, static_cast<int>(keyframes.size()));
    EXPECT_EQ(threaded_update.ba_ms.size(), keyframes.size());
    EXPECT_EQ(mapper.TakeUpdate().keyframes_done, 0);  // taken
  }
  // The same jobs in the same order: bit for bit the same window.
  EXPECT_EQ(threaded_update.window_ids, inline_update.window_ids);
  // Marginalised down to the window's size; the newest two always stay.
  ASSERT_EQ(threaded_update.window_ids.size(), static_cast<std::size_t>(kWindow));
  EXPECT_EQ(threaded_update.window_ids[kWindow - 2], 12);
  EXPECT_EQ(threaded_update.window_ids[kWindow - 1], 14);
  ASSERT_EQ(threaded_update.poses.size(), inline_update.poses.size());
  const Trajectory& truth = *Sequence().ground_truth();
  for (const auto& [id, pose] : inline_update.poses) {
    EXPECT_TRUE(threaded_update.poses.at(id).matrix() == pose.matrix()) << "keyframe " << id;
    // And refined: the 2 cm perturbations are down to a few millimetres.
    const Eigen::Isometry3d d = truth[id].T_w_b.inverse() * pose;
    EXPECT_LT(d.translation().norm(), 0.01) << "keyframe " << id;
  }
}

TEST(Mapper, ARestartDropsTheWindow) {
  std::vector<WindowKeyframe> keyframes = PerturbedKeyframes();
  Mapper mapper(Sequence().rig(), WindowBAOptions(), 6, true);
  mapper.Submit(keyframes[0], false);
  mapper.Submit(keyframes[1], false);
  mapper.Submit(keyframes[2], true);
  mapper.WaitUntilIdle();
  const MappingUpdate update = mapper.TakeUpdate();
  EXPECT_EQ(update.keyframes_done, 3);
  EXPECT_EQ(update.window_ids, (std::vector<int>{4}));
}

struct RunOutputs {
  RunSummary summary;
  std::string trajectory, keyframes;
  std::vector<std::string> timing;
};

RunOutputs RunOnce(const testing::TempDir& dir, bool mapping_thread, int read_ahead,
               const std::function<bool()>& stop = nullptr) {
  OdometryOptions odometry;
  odometry.mapping_thread = mapping_thread;
  RunOptions options;
  options.out_dir = dir.path();
  options.read_ahead = read_ahead;
  options.stop_requested = stop;
  RunOutputs out;
  out.summary = RunOdometry(Sequence(), odometry, options);
  out.trajectory = ReadText(dir.File("trajectory.tum"));
  out.keyframes = ReadText(dir.File("keyframes.tum"));
  std::stringstream timing(ReadText(dir.File("timing.csv")));
  for (std::string line; std::getline(timing, line);) out.timing.push_back(line);
  return out;
}

// Frames timing.csv marks as keyframes (column 4).
int KeyframeRows(const std::vector<std::string>& timing) {
  int keyframes = 0;
  for (std::size_t i = 1; i < timing.size(); ++i) {
    std::stringstream row(timing[i]);
    std::string field;
    for (int column = 0; column < 4; ++column) std::getline(row, field, ',');
    keyframes += field == "1";
  }
  return keyframes;
}

TEST(RunSession, OneThreadRepeatsBitForBitAndReadingAheadChangesNothing) {
  testing::TempDir a, b, c;
  const RunOutputs first = RunOnce(a, false, 0);
  const RunOutputs again = RunOnce(b, false, 0);
  const RunOutputs ahead = RunOnce(c, false, 2);
  EXPECT_EQ(first.summary.frames, kFrames);
  EXPECT_EQ(first.summary.tracked, kFrames);
  EXPECT_EQ(again.trajectory, first.trajectory);
  EXPECT_EQ(again.keyframes, first.keyframes);
  EXPECT_EQ(ahead.trajectory, first.trajectory);
  EXPECT_EQ(ahead.keyframes, first.keyframes);
  ASSERT_TRUE(first.summary.ate);
  EXPECT_LT(first.summary.ate->ape.stats.rmse, 0.02);
}

// The largest distance between the positions of equally stamped poses;
// infinite when the stamps differ.
double LargestDifference(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double largest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].t != b[i].t) return std::numeric_limits<double>::infinity();
    largest = std::max(largest, (a[i].T_w_b.translation() - b[i].T_w_b.translation()).norm());
  }
  return largest;
}

TEST(RunSession, TheMappingThreadDoesTheSameWorkAndLosesNothing) {
  testing::TempDir a, b;
  const RunOutputs sequential = RunOnce(a, false, 0);
  const RunOutputs threaded = RunOnce(b, true, 2);
  EXPECT_EQ(threaded.summary.tracked, kFrames);
  EXPECT_EQ(threaded.summary.frames, kFrames);
  const Trajectory frames = ReadTumTrajectory(b.File("trajectory.tum"));
  const Trajectory keyframes = ReadTumTrajectory(b.File("keyframes.tum"));
  // Every frame and every keyframe made is written once.
  EXPECT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(static_cast<int>(keyframes.size()), KeyframeRows(threaded.timing));
  EXPECT_EQ(threaded.summary.keyframes, static_cast<int>(keyframes.size()));
  EXPECT_GE(keyframes.size(), 3u);
  EXPECT_GT(threaded.summary.map_points, 0u);
  // The tracker does not depend on when the BA finishes, and each keyframe
  // enters the window where its reference keyframe is by then: the window
  // refines the same keyframes to the same poses (to rounding; this sequence
  // has no scan times and no camera time offsets, which would follow the
  // motion estimated at the time). A frame's pose follows its keyframe's
  // refined pose, at most one BA later than in one thread.
  EXPECT_LT(LargestDifference(keyframes, ReadTumTrajectory(a.File("keyframes.tum"))), 1e-9);
  EXPECT_LT(LargestDifference(frames, ReadTumTrajectory(a.File("trajectory.tum"))), 0.005);
  ASSERT_TRUE(threaded.summary.ate && sequential.summary.ate);
  EXPECT_LT(threaded.summary.ate->ape.stats.rmse, sequential.summary.ate->ape.stats.rmse + 0.002);
}

TEST(RunSession, AStopRequestEndsTheRunWithEveryOutputWritten) {
  for (bool threaded : {false, true}) {
    testing::TempDir dir;
    int asked = 0;
    const RunOutputs out = RunOnce(dir, threaded, threaded ? 2 : 0, [&asked] { return ++asked >= 6; });
    EXPECT_TRUE(out.summary.stopped);
    EXPECT_EQ(out.summary.frames, 6);
    EXPECT_EQ(ReadTumTrajectory(dir.File("trajectory.tum")).size(), 6u);
    EXPECT_EQ(out.timing.size(), 7u);  // a header and 6 frames
    EXPECT_EQ(static_cast<int>(ReadTumTrajectory(dir.File("keyframes.tum")).size()), KeyframeRows(out.timing));
    const auto metrics = testing::ParseFlatJson(ReadText(dir.File("metrics.json")));
    EXPECT_EQ(metrics.at("frames"), "6");
  }
}

TEST(RunSession, AFirstFrameOutsideTheSequenceIsAnInputError) {
  testing::TempDir dir;
  RunOptions options;
  options.out_dir = dir.path();
  options.start_frame = kFrames;
  EXPECT_THROW(RunOdometry(Sequence(), OdometryOptions(), options), InputError);
}

}  // namespace
}  // namespace pdlvo
