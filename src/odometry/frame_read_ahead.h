#pragma once
// Frames of a dataset in order, read and decoded ahead on a thread of its own
// while the caller works on the previous ones, into a small bounded queue.
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "io/dataset.h"

namespace pdlvo {

struct ReadFrame {
  Frame frame;
  double read_ms = 0.0;  // the time reading it took (on the reader thread)
};

class FrameReadAhead {
 public:
  // Frames [begin, end) of `dataset`, read tolerantly (a missing or corrupt
  // file costs only its own image or scan, Frame::faults says which). With
  // depth > 0 a reader thread stays at most `depth` frames ahead; with 0 each
  // frame is read when Next asks for it. `dataset` must outlive this.
  FrameReadAhead(const Dataset& dataset, int begin, int end, int depth);
  // Stops the reader; frames read and not taken are dropped.
  ~FrameReadAhead();
  FrameReadAhead(const FrameReadAhead&) = delete;
  FrameReadAhead& operator=(const FrameReadAhead&) = delete;

  // The next frame; nullopt after the last. Rethrows an error of the reader
  // (one that is not a per-frame fault, e.g. a dataset folder removed).
  std::optional<ReadFrame> Next();

 private:
  ReadFrame Read(int index) const;
  void Loop();

  const Dataset& dataset_;
  int next_, end_;
  std::size_t depth_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<ReadFrame> queue_;
  int next_to_read_;
  bool stopping_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once the rest exists
};

}  // namespace pdlvo
