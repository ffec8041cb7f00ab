#pragma once
// Rollouts accepted from actors, waiting for an update: bounded in envs,
// stale ones dropped, each batch taken oldest first and put in an order that
// does not depend on which actor's rollout arrived first.
#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "common/wire/rollout_codec.h"
#include "irvic/wire.pb.h"
#include "learner/pipeline_limits.h"

namespace irvic::learner {

struct QueuedRollout {
  int actor_id = -1;
  uint64_t param_version = 0;
  uint64_t sequence = 0;
  int num_envs = 0;
  std::unique_ptr<proto::Envelope> message;  // owns the bytes `view` points into
  wire::RolloutView view;
};

class RolloutQueue {
 public:
  explicit RolloutQueue(PipelineLimits limits) : limits_(limits) {}

  // False, and nothing queued, when it would take the queue past its capacity.
  bool push(QueuedRollout rollout);
  // Drops the rollouts too old to train on at learner_version; returns how many.
  int drop_stale(uint64_t learner_version);
  // Whether a batch's worth of envs is queued.
  bool ready() const { return queued_envs_ >= limits_.batch_envs; }
  // The oldest rollouts that make up one batch (at least batch_envs envs),
  // sorted by (parameter version, actor, sequence); empty unless ready().
  // They stay queued until pop_batch().
  std::vector<const QueuedRollout*> next_batch() const;
  // Removes the rollouts next_batch() returned.
  void pop_batch(size_t rollouts);

  int queued_envs() const { return queued_envs_; }
  size_t size() const { return queue_.size(); }
  const PipelineLimits& limits() const { return limits_; }

 private:
  PipelineLimits limits_;
  std::deque<QueuedRollout> queue_;
  int queued_envs_ = 0;
};

}  // namespace irvic::learner
