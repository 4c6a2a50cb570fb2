#pragma once
// A recorded sequence as the tools see it, whatever its on-disk format: a rig,
// the frames' times, optional ground truth and frame-by-frame loading.
// Implementations: SequenceReader (pdlvo, docs/design.md 5), KittiRawReader (5.4),
// NcltReader (5.2); OpenDataset (open_dataset.h) picks one.
#include <optional>
#include <string>
#include <vector>

#include "camera/rig.h"
#include "common/errors.h"
#include "geometry/trajectory.h"
#include "io/frame.h"

namespace pdlvo {

struct FrameStamp {
  int index = 0;           // the frame's number in its dataset (a file name's number for most formats)
  double timestamp = 0.0;  // seconds, strictly increasing from frame to frame
};

class Dataset {
 public:
  virtual ~Dataset() = default;

  // The folder the dataset was opened from.
  virtual const std::string& dir() const = 0;
  virtual const Rig& rig() const = 0;
  virtual const std::vector<FrameStamp>& stamps() const = 0;
  int num_frames() const { return static_cast<int>(stamps().size()); }

  // T_w_body, when the dataset has ground truth. Readers of foreign formats give
  // exactly one pose per frame, at the frame's time, with w = the body frame of
  // the first frame; the pdlvo format gives its groundtruth.tum as written.
  virtual const std::optional<Trajectory>& ground_truth() const = 0;

  // Loads frame number i (0-based position in stamps()) as far as its files
  // allow: an image that is missing, corrupt or of the wrong size is left
  // empty, so is a missing or corrupt scan, and each such fault is a line of
  // frame.faults. Raises InputError only when i is not a frame position.
  virtual Frame ReadFrameTolerant(int i) const = 0;

  // Loads frame number i whole: raises InputError with the first fault
  // ReadFrameTolerant would record.
  Frame ReadFrame(int i) const;

  // One line for a person: format, folder, frames, cameras, ground truth.
  virtual std::string Description() const = 0;

  // What the reader skipped or assumed (frames without an image, timestamps it
  // made up, ...), one line each; tools print them on stderr.
  virtual std::vector<std::string> Warnings() const { return {}; }
};

// Checks shared by the readers: InputError naming the dataset folder when
// `i` is not a frame position, FileError naming the image when its size is
// not the rig camera's.
void CheckFramePosition(const std::string& dir, int i, int num_frames);
void CheckImageSize(const ImageF& image, const RigCamera& camera, const std::string& path);

// Returns load(); when it raises InputError, appends the message to *faults
// and returns an empty value instead. The readers load each file of a frame so.
template <typename Load>
auto LoadOrRecordFault(Load&& load, std::vector<std::string>* faults) -> decltype(load()) {
  try {
    return load();
  } catch (const InputError& error) {
    faults->push_back(error.what());
    return {};
  }
}

}  // namespace pdlvo
