#include <gtest/gtest.h>

#include <filesystem>

#include "common/errors.h"
#include "io/open_dataset.h"
#include "io/sequence.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace pdlvo {
namespace {

using testing::ErrorOf;

Rig OneCameraRig() {
  Rig rig;
  RigCamera cam;
  cam.name = "cam0";
  cam.intrinsics = PinholeCamera{16, 12, 20.0, 20.0, 7.5, 5.5};
  rig.cameras.push_back(cam);
  return rig;
}

void WritePdlvoSequence(const std::string& dir) {
  SequenceWriter writer(dir, OneCameraRig());
  for (int i = 0; i < 2; ++i) {
    Frame frame;
    frame.index = i;
    frame.timestamp = 0.5 * i;
    frame.images.push_back(ImageF(12, 16, 100.0f + i));
    writer.WriteFrame(frame);
  }
}

TEST(OpenDataset, FormatNamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (const std::string name : {"auto", "pdlvo", "kitti", "nclt", "ford"})
    EXPECT_EQ(DatasetFormatName(ParseDatasetFormat(name)), name);
  const std::string error = ErrorOf([] { ParseDatasetFormat("kitty"); });
  EXPECT_NE(error.find("unknown dataset format 'kitty'"), std::string::npos) << error;
  EXPECT_NE(error.find("auto|pdlvo|kitti|nclt|ford"), std::string::npos) << error;
}

TEST(OpenDataset, AutoDetectsAPdlvoSequenceAndReadsItLikeSequenceReader) {
  testing::TempDir tmp;
  WritePdlvoSequence(tmp.File("seq"));
  EXPECT_EQ(DetectDatasetFormat(tmp.File("seq")), DatasetFormat::kPdlvo);
  for (DatasetFormat format : {DatasetFormat::kAuto, DatasetFormat::kPdlvo}) {
    const std::unique_ptr<Dataset> dataset = OpenDataset(tmp.File("seq"), format, {});
    ASSERT_EQ(dataset->num_frames(), 2);
    EXPECT_EQ(dataset->rig().num_cameras(), 1);
    EXPECT_EQ(dataset->stamps()[1].timestamp, 0.5);
    EXPECT_FALSE(dataset->ground_truth());
    EXPECT_EQ(dataset->ReadFrame(1).images[0](3, 4), 101.0f);
    EXPECT_NE(dataset->Description().find("pdlvo sequence"), std::string::npos);
    EXPECT_NE(dataset->Description().find("2 frames"), std::string::npos);
  }
}

TEST(OpenDataset, UnknownLayoutNamesTheFolderAndWhatWasLookedFor) {
  testing::TempDir tmp;
  tmp.Write("empty/readme.txt", "nothing here");
  const std::string error = ErrorOf([&] { OpenDataset(tmp.File("empty"), DatasetFormat::kAuto, {}); });
  EXPECT_EQ(error.find(tmp.File("empty") + ": no known dataset layout"), 0u) << error;
  EXPECT_NE(error.find("rig.yaml + frames.csv (pdlvo)"), std::string::npos) << error;
  EXPECT_NE(error.find("IMAGES + Timestamp.log (ford)"), std::string::npos) << error;
  EXPECT_NE(ErrorOf([&] { OpenDataset(tmp.File("nope"), DatasetFormat::kAuto, {}); }).find("does not exist"),
            std::string::npos);
  // An explicit format goes to its reader, which names the missing file.
  EXPECT_NE(ErrorOf([&] { OpenDataset(tmp.File("empty"), DatasetFormat::kPdlvo, {}); }).find("rig.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace pdlvo
