#pragma once
// What the learners of a data-parallel run agree on: that they train the
// same run, and before each update whether to stop and what every rank's
// batch held; after it, the episodes and metrics of every rank's batch. Two
// collectives per update besides the gradient sum, each a round trip between
// processes. Torch-free: the collectives are methods::LearnerGroup's.
#include <vector>

#include "common/methods/learner_group.h"
#include "common/methods/method.h"
#include "common/rollout/rollout.h"
#include "irvic/config.pb.h"

namespace irvic::learner {

// Throws std::runtime_error naming the first setting where this rank's
// config differs from rank 0's in what the update depends on (everything but
// the per-rank runtime settings: endpoints, actor counts, checkpoints).
void require_same_run(const proto::RunConfig& mine, const proto::RunConfig& rank0, int rank);

// One rank's batch as the learner takes it from its queue.
struct BatchSummary {
  bool stop = false;  // this rank was asked to stop
  double envs = 0;
  double lag_sum = 0;  // policy lag times envs, over the rollouts
  std::vector<rollout::EpisodeRecord> episodes;  // ended in the batch
};

// Before an update (one collective): whether any rank stops (then none
// updates), and the envs, lag and episode counts of every rank's batch.
struct BatchAgreement {
  bool stop = false;
  double envs = 0;
  double lag_sum = 0;
  std::vector<size_t> episodes_per_rank;
};
BatchAgreement agree_on_batch(methods::LearnerGroup& group, const BatchSummary& local);

// After the update (one collective): every rank's episodes, rank by rank,
// returned; and in place each metric's mean over the ranks, rank r's weighted
// by its share of the envs.
std::vector<rollout::EpisodeRecord> combine_after_update(methods::LearnerGroup& group,
                                                         const BatchAgreement& agreement,
                                                         const BatchSummary& local, methods::Metrics& metrics);

}  // namespace irvic::learner
