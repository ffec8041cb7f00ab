#pragma once
// Periodic checkpoints off the update's path: the learner hands a snapshot
// to a writer thread and goes on. One snapshot at most is in flight; one
// handed over while another is still being written is refused (the learner
// tries again at its next loop), never queued.
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "common/wire/checkpoint_codec.h"
#include "learner/run_directory.h"

namespace irvic::learner {

class CheckpointWriter {
 public:
  CheckpointWriter(const RunDirectory& run_dir, int keep);
  ~CheckpointWriter();  // finishes the write in flight
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  // Takes `data` for the writer thread and returns true, or returns false
  // (leaving `data` alone) while the previous snapshot is still being
  // written. A failed write (a full disk) is logged; the older checkpoints stay.
  bool try_write(wire::CheckpointData& data);
  // After the write in flight, if any: on the calling thread, throwing on failure.
  std::string write_now(const wire::CheckpointData& data);
  // Whether a snapshot is still pending or being written.
  bool busy() const;
  // Blocks until no write is in flight.
  void wait_idle();

 private:
  void loop();

  const RunDirectory& run_dir_;
  const int keep_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<wire::CheckpointData> pending_;
  bool busy_ = false;  // a snapshot pending or being written
  bool stopping_ = false;
  std::thread thread_;  // last: started once the rest is set up
};

}  // namespace irvic::learner
