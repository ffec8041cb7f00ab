#include "learner/checkpoint_writer.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace irvic::learner {

CheckpointWriter::CheckpointWriter(const RunDirectory& run_dir, int keep)
    : run_dir_(run_dir), keep_(keep), thread_([this] { loop(); }) {}

CheckpointWriter::~CheckpointWriter() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !busy_; });
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

bool CheckpointWriter::try_write(wire::CheckpointData& data) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_) return false;
    pending_ = std::move(data);
    busy_ = true;
  }
  changed_.notify_all();
  return true;
}

std::string CheckpointWriter::write_now(const wire::CheckpointData& data) {
  wait_idle();
  return run_dir_.write_checkpoint(data, keep_);
}

void CheckpointWriter::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
}

bool CheckpointWriter::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

void CheckpointWriter::loop() {
  while (true) {
    wire::CheckpointData data;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return pending_.has_value() || stopping_; });
      if (!pending_) return;
      data = std::move(*pending_);
      pending_.reset();
    }
    try {
      const std::string path = run_dir_.write_checkpoint(data, keep_);
      spdlog::debug("checkpoint v{} at {} env steps: {}", data.version, data.env_steps, path);
    } catch (const std::exception& e) {
      spdlog::error("{}; training goes on from v{}, the checkpoints before it are kept; free space under {}",
                    e.what(), data.version, run_dir_.path());
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
    }
    changed_.notify_all();
  }
}

}  // namespace irvic::learner
