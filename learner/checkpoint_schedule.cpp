#include "learner/checkpoint_schedule.h"

#include "common/system/clock.h"

namespace irvic::learner {

CheckpointSchedule::CheckpointSchedule(const RunDirectory& run_dir, const proto::RuntimeConfig& runtime,
                                       std::function<wire::CheckpointData()> snapshot,
                                       std::function<void()> flush_metrics)
    : writer_(std::make_unique<CheckpointWriter>(run_dir, runtime.keep_checkpoints())),
      interval_updates_(runtime.checkpoint_interval_updates()),
      interval_s_(runtime.checkpoint_interval_s()),
      snapshot_(std::move(snapshot)),
      flush_metrics_(std::move(flush_metrics)) {}

void CheckpointSchedule::start(double now_s, uint64_t updates) {
  last_s_ = now_s - interval_s_;
  last_updates_ = updates;
}

void CheckpointSchedule::maybe_checkpoint(double now_s, uint64_t updates) {
  // By updates: at every multiple of the interval, waiting for the write in
  // flight, so that a kill redoes at most that many.
  const bool updates_due = interval_updates_ > 0 && updates / interval_updates_ > last_updates_ / interval_updates_;
  if (updates_due) {
    requested(updates);
  } else if (now_s - last_s_ >= interval_s_) {
    periodic(updates);
  }
}

void CheckpointSchedule::requested(uint64_t updates) {
  writer_->wait_idle();
  periodic(updates);
}

// A snapshot for the writer thread, when there is something new to save and
// the last one is written. A failed write (a full disk) does not stop
// training: the older checkpoints stay and the next interval tries again.
void CheckpointSchedule::periodic(uint64_t updates) {
  if (updates == last_updates_ || writer_->busy()) return;
  wire::CheckpointData snapshot = snapshot_();
  flush_metrics_();
  if (writer_->try_write(snapshot)) {
    last_s_ = system::monotonic_s();
    last_updates_ = updates;
  }
}

std::string CheckpointSchedule::write_now(uint64_t updates) {
  flush_metrics_();
  const std::string path = writer_->write_now(snapshot_());
  last_s_ = system::monotonic_s();
  last_updates_ = updates;
  return path;
}

}  // namespace irvic::learner
