#pragma once
// What the learners of a data-parallel run agree on: that they train the
// same run, and before each update whether to stop and what every rank's
// batch held; after it, the metrics over every rank's batch. Torch-free: the
// collectives are methods::LearnerGroup's.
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

struct BatchSummary {
  bool stop = false;  // a rank was asked to stop: no rank updates
  double envs = 0;
  double lag_sum = 0;  // policy lag times envs, over the rollouts
  std::vector<rollout::EpisodeRecord> episodes;  // ended in the batch, rank by rank
};

// Every rank's summary combined, the same on every rank (two collectives).
BatchSummary agree_on_batch(methods::LearnerGroup& group, const BatchSummary& local);

// In place: each value becomes its mean over the ranks, rank r's weighted by
// its share of the envs (`weight`: local envs / all ranks' envs).
void average_metrics(methods::LearnerGroup& group, methods::Metrics& metrics, double weight);

}  // namespace irvic::learner
