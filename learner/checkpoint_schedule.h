#pragma once
// When the learner checkpoints: every checkpoint_interval_s on the writer
// thread (skipped while a write is in flight), at every multiple of
// checkpoint_interval_updates and when the method asks (after the write in
// flight), and at the end on the calling thread. The metrics are flushed
// before each snapshot, so that no row a checkpoint covers is lost.
#include <cstdint>
#include <functional>
#include <memory>

#include "common/wire/checkpoint_codec.h"
#include "irvic/config.pb.h"
#include "learner/checkpoint_writer.h"

namespace irvic::learner {

class CheckpointSchedule {
 public:
  // `snapshot`: the run's state now; `flush_metrics`: before every snapshot.
  CheckpointSchedule(const RunDirectory& run_dir, const proto::RuntimeConfig& runtime,
                     std::function<wire::CheckpointData()> snapshot, std::function<void()> flush_metrics);
  // Before the first update of this start (`updates` so far, from a resume):
  // the first periodic checkpoint comes right after the first update.
  void start(double now_s, uint64_t updates);
  // After each step of the loop.
  void maybe_checkpoint(double now_s, uint64_t updates);
  // Due now (the method asked): waits for the write in flight, not for its own.
  void requested(uint64_t updates);
  // On this thread, after the write in flight; throws on failure. Returns the path.
  std::string write_now(uint64_t updates);

 private:
  void periodic(uint64_t updates);

  std::unique_ptr<CheckpointWriter> writer_;
  const uint64_t interval_updates_;
  const double interval_s_;
  std::function<wire::CheckpointData()> snapshot_;
  std::function<void()> flush_metrics_;
  double last_s_ = 0.0;
  uint64_t last_updates_ = 0;
};

}  // namespace irvic::learner
