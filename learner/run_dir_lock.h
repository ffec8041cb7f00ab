#pragma once
// An exclusive lock on a run dir for the learner's lifetime (flock on
// <run dir>/learner.lock, released by the kernel when the process dies): a
// second learner started on a live run is refused before it touches the run's
// endpoint, shared memory or checkpoints.
#include <string>

namespace irvic::learner {

class RunDirLock {
 public:
  // Throws std::runtime_error naming the holder's pid when another learner holds it.
  explicit RunDirLock(const std::string& run_dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace irvic::learner
