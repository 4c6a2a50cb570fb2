#include "problems/tracking_problem.h"

#include <gtest/gtest.h>

#include <random>

#include "core/sequence.h"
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

TEST(TrackingProblem, CampusFromIdentityIsAccurate) {
  const Sequence seq("campus_day", 12);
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

}  // namespace
}  // namespace pdlvo
