#include "odometry/frame_read_ahead.h"

#include <chrono>
#include <utility>

namespace pdlvo {

FrameReadAhead::FrameReadAhead(const Dataset& dataset, int begin, int end, int depth)
    : dataset_(dataset), next_(begin), end_(end), depth_(depth > 0 ? depth : 0), next_to_read_(begin) {
  if (depth_ > 0 && begin < end) thread_ = std::thread(&FrameReadAhead::Loop, this);
}

FrameReadAhead::~FrameReadAhead() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

ReadFrame FrameReadAhead::Read(int index) const {
  const auto start = std::chrono::steady_clock::now();
  ReadFrame read{dataset_.ReadFrameTolerant(index), 0.0};
  read.read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return read;
}

std::optional<ReadFrame> FrameReadAhead::Next() {
  if (next_ >= end_) return std::nullopt;
  if (!thread_.joinable()) return Read(next_++);
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !queue_.empty() || error_; });
  if (queue_.empty()) std::rethrow_exception(error_);
  ReadFrame read = std::move(queue_.front());
  queue_.pop_front();
  ++next_;
  changed_.notify_all();
  return read;
}

void FrameReadAhead::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (next_to_read_ < end_) {
    changed_.wait(lock, [this] { return queue_.size() < depth_ || stopping_; });
    if (stopping_) return;
    const int index = next_to_read_++;
    lock.unlock();
    try {
      ReadFrame read = Read(index);
      lock.lock();
      queue_.push_back(std::move(read));
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      changed_.notify_all();
      return;
    }
    changed_.notify_all();
  }
}

}  // namespace pdlvo
