#include "learner/rollout_queue.h"

#include <algorithm>
#include <tuple>

namespace irvic::learner {

bool RolloutQueue::push(QueuedRollout rollout) {
  if (queued_envs_ + rollout.num_envs > limits_.queue_capacity_envs()) return false;
  queued_envs_ += rollout.num_envs;
  queue_.push_back(std::move(rollout));
  return true;
}

int RolloutQueue::drop_stale(uint64_t learner_version) {
  int dropped = 0;
  while (!queue_.empty() && limits_.stale(learner_version, queue_.front().param_version)) {
    queued_envs_ -= queue_.front().num_envs;
    queue_.pop_front();
    ++dropped;
  }
  return dropped;
}

std::vector<const QueuedRollout*> RolloutQueue::next_batch() const {
  std::vector<const QueuedRollout*> parts;
  if (!ready()) return parts;
  int envs = 0;
  for (const auto& q : queue_) {
    parts.push_back(&q);
    envs += q.num_envs;
    if (envs >= limits_.batch_envs) break;
  }
  // Arrival order is timing; the batch order must not be.
  std::sort(parts.begin(), parts.end(), [](const QueuedRollout* a, const QueuedRollout* b) {
    return std::tie(a->param_version, a->actor_id, a->sequence) < std::tie(b->param_version, b->actor_id, b->sequence);
  });
  return parts;
}

void RolloutQueue::pop_batch(size_t rollouts) {
  for (size_t i = 0; i < rollouts && !queue_.empty(); ++i) {
    queued_envs_ -= queue_.front().num_envs;
    queue_.pop_front();
  }
}

}  // namespace irvic::learner
