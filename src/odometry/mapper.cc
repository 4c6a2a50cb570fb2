#include "odometry/mapper.h"

#include <chrono>
#include <utility>

#include "geometry/se3.h"

namespace pdlvo {

Mapper::Mapper(const Rig& rig, const WindowBAOptions& options, int window_size, bool own_thread)
    : rig_(rig), options_(options), window_size_(window_size), window_(rig, options) {
  if (own_thread) thread_ = std::thread(&Mapper::Loop, this);
}

Mapper::~Mapper() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void Mapper::Submit(WindowKeyframe keyframe, bool restart_window, int reference_id,
                    const Eigen::Isometry3d& T_reference_keyframe) {
  Job job{std::move(keyframe), restart_window, reference_id, T_reference_keyframe};
  if (!thread_.joinable()) {
    Process(std::move(job));
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return queue_.size() < kMaxQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back(std::move(job));
  changed_.notify_all();
}

MappingUpdate Mapper::TakeUpdate() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  return std::exchange(update_, MappingUpdate());
}

void Mapper::WaitUntilIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

void Mapper::Process(Job job) {
  const auto start = std::chrono::steady_clock::now();
  if (job.restart_window) window_ = WindowBA(rig_, options_);
  if (const WindowKeyframe* reference = window_.keyframe(job.reference_id))
    job.keyframe.T_w_b = PoseToVector(PoseFromArray(reference->T_w_b.data()) * job.T_reference_keyframe);
  window_.AddKeyframe(std::move(job.keyframe));
  if (window_.keyframes().size() >= 2) window_.Optimize();
  // Marginalising leaves the poses as the optimisation left them.
  std::map<int, Eigen::Isometry3d> poses;
  for (const WindowKeyframe& k : window_.keyframes()) poses[k.id] = PoseFromArray(k.T_w_b.data());
  while (static_cast<int>(window_.keyframes().size()) > window_size_)
    window_.Marginalize(window_.KeyframeToMarginalize());
  std::vector<int> window_ids;
  for (const WindowKeyframe& k : window_.keyframes()) window_ids.push_back(k.id);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  std::lock_guard<std::mutex> lock(mutex_);
  ++update_.keyframes_done;
  for (const auto& [id, pose] : poses) update_.poses[id] = pose;
  update_.window_ids = std::move(window_ids);
  update_.ba_ms.push_back(ms);
}

void Mapper::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, with nothing left to do
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    changed_.notify_all();  // a place in the queue is free
    lock.unlock();
    try {
      Process(std::move(job));
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      busy_ = false;
      queue_.clear();
      changed_.notify_all();
      return;
    }
    lock.lock();
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace pdlvo
