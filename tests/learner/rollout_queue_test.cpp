// The learner's rollout queue and the pipeline sizes behind it, without a model or a socket.
#include <gtest/gtest.h>

#include "learner/rollout_queue.h"

using namespace irvic;

namespace {

learner::QueuedRollout queued(int actor, uint64_t version, uint64_t sequence, int envs) {
  learner::QueuedRollout q;
  q.actor_id = actor;
  q.param_version = version;
  q.sequence = sequence;
  q.num_envs = envs;
  return q;
}

std::vector<std::pair<int, uint64_t>> order(const std::vector<const learner::QueuedRollout*>& parts) {
  std::vector<std::pair<int, uint64_t>> out;
  for (const auto* p : parts) out.emplace_back(p->actor_id, p->sequence);
  return out;
}

}  // namespace

TEST(PipelineLimits, DerivesEverySizeFromTheLagAndTheBatch) {
  const learner::PipelineLimits lag0{16, 0}, lag2{16, 2};
  EXPECT_EQ(lag0.credit_target_envs(), 16);
  EXPECT_EQ(lag2.credit_target_envs(), 48);
  EXPECT_EQ(lag2.queue_capacity_envs(), 48 + 16 + learner::PipelineLimits::kLateRolloutSlack_envs);
  EXPECT_EQ(lag0.shared_parameter_slots(), 2);
  EXPECT_EQ(lag2.shared_parameter_slots(), 4);
  EXPECT_FALSE(lag2.stale(7, 5));
  EXPECT_TRUE(lag2.stale(8, 5));
  EXPECT_TRUE(lag0.stale(1, 0));
}

TEST(PipelineLimits, ComeFromTheRunConfig) {
  proto::RunConfig config;
  config.mutable_a2c()->set_batch_envs(64);
  config.mutable_runtime()->set_max_policy_lag(1);
  const learner::PipelineLimits limits = learner::pipeline_limits(config);
  EXPECT_EQ(limits.batch_envs, 64);
  EXPECT_EQ(limits.max_policy_lag, 1);
}

TEST(RolloutQueue, IsReadyAtABatchOfEnvsAndTakesTheOldestInAnOrderArrivalDoesNotSet) {
  learner::RolloutQueue queue({16, 1});
  ASSERT_TRUE(queue.push(queued(1, 0, 0, 8)));
  EXPECT_FALSE(queue.ready());
  EXPECT_TRUE(queue.next_batch().empty());
  ASSERT_TRUE(queue.push(queued(0, 0, 0, 8)));
  ASSERT_TRUE(queue.push(queued(0, 0, 1, 8)));
  EXPECT_TRUE(queue.ready());
  EXPECT_EQ(queue.queued_envs(), 24);
  // The first two to arrive, actor 0 before actor 1.
  const auto batch = queue.next_batch();
  EXPECT_EQ(order(batch), (std::vector<std::pair<int, uint64_t>>{{0, 0}, {1, 0}}));
  queue.pop_batch(batch.size());
  EXPECT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue.queued_envs(), 8);
  EXPECT_EQ(queue.next_batch().size(), 0u);
}

TEST(RolloutQueue, SortsABatchByVersionThenActorThenSequence) {
  learner::RolloutQueue queue({24, 3});
  ASSERT_TRUE(queue.push(queued(2, 1, 5, 8)));
  ASSERT_TRUE(queue.push(queued(1, 1, 9, 8)));
  ASSERT_TRUE(queue.push(queued(3, 0, 7, 8)));
  EXPECT_EQ(order(queue.next_batch()), (std::vector<std::pair<int, uint64_t>>{{3, 7}, {1, 9}, {2, 5}}));
}

TEST(RolloutQueue, DropsWhatWouldPassItsCapacityAndKeepsTheRest) {
  const learner::PipelineLimits limits{16, 0};
  learner::RolloutQueue queue(limits);
  const int cap = limits.queue_capacity_envs();
  ASSERT_TRUE(queue.push(queued(0, 0, 0, cap - 4)));
  EXPECT_FALSE(queue.push(queued(0, 0, 1, 8)));
  EXPECT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue.queued_envs(), cap - 4);
  EXPECT_TRUE(queue.push(queued(0, 0, 2, 4)));
  EXPECT_EQ(queue.queued_envs(), cap);
}

TEST(RolloutQueue, DropsRolloutsOlderThanTheLagAllows) {
  learner::RolloutQueue queue({8, 1});
  ASSERT_TRUE(queue.push(queued(0, 3, 0, 8)));
  ASSERT_TRUE(queue.push(queued(1, 4, 0, 8)));
  ASSERT_TRUE(queue.push(queued(0, 5, 1, 8)));
  EXPECT_EQ(queue.drop_stale(5), 1);
  EXPECT_EQ(queue.size(), 2u);
  EXPECT_EQ(queue.queued_envs(), 16);
  EXPECT_EQ(queue.drop_stale(5), 0);
  EXPECT_EQ(order(queue.next_batch()), (std::vector<std::pair<int, uint64_t>>{{1, 0}}));
}
