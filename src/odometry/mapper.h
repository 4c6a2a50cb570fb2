#pragma once
// The odometry's mapping: the window bundle adjustment of the keyframes and
// the marginalisation of those that leave, either inline in the caller's
// thread (one order of work, a run repeats bit for bit) or on a thread of its
// own beside tracking, as in DSO: the tracker goes on against the newest
// keyframe while the window is refined, and picks up the refined poses when
// they are ready.
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "camera/rig.h"
#include "problems/window_ba.h"

namespace pdlvo {

// What the mapping finished since the caller last asked.
struct MappingUpdate {
  int keyframes_done = 0;                      // submitted keyframes processed, in submission order
  std::map<int, Eigen::Isometry3d> poses;      // the window's latest T_w_b, by keyframe id
  std::vector<int> window_ids;                 // the window after the newest of them, oldest first
  std::vector<double> ba_ms;                   // the time each of them took
};

class Mapper {
 public:
  // `own_thread` false: Submit does the work before it returns.
  Mapper(const Rig& rig, const WindowBAOptions& options, int window_size, bool own_thread);
  // Finishes the keyframes already submitted.
  ~Mapper();
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  // Adds the keyframe to the window (a new window with `restart_window`),
  // refines the window and marginalises down to window_size keyframes. A
  // keyframe tracked against keyframe `reference_id` of the window starts at
  // that keyframe's latest pose x T_reference_keyframe (on its own thread the
  // BA may have moved the reference since); otherwise (-1, or no longer in
  // the window) at its own T_w_b. On its own thread, waits while kMaxQueued
  // keyframes are waiting already, which bounds the memory when the mapping
  // falls behind.
  void Submit(WindowKeyframe keyframe, bool restart_window, int reference_id = -1,
              const Eigen::Isometry3d& T_reference_keyframe = Eigen::Isometry3d::Identity());

  // What finished since the last call (keyframes_done 0: nothing). Rethrows
  // an error the mapping thread met.
  MappingUpdate TakeUpdate();

  // Returns once every submitted keyframe is processed.
  void WaitUntilIdle();

  static constexpr std::size_t kMaxQueued = 2;

 private:
  struct Job {
    WindowKeyframe keyframe;
    bool restart_window;
    int reference_id;
    Eigen::Isometry3d T_reference_keyframe;
  };
  // Adds, optimises and marginalises; touches window_ only.
  void Process(Job job);
  void Loop();

  Rig rig_;
  WindowBAOptions options_;
  int window_size_;
  WindowBA window_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  bool busy_ = false;
  bool stopping_ = false;
  MappingUpdate update_;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once the rest exists
};

}  // namespace pdlvo
