#include "learner/data_parallel/rank_agreement.h"

#include <stdexcept>
#include <string>

#include "common/config/run_config.h"

namespace irvic::learner {
namespace {

[[noreturn]] void differs(const std::string& what, int rank) {
  throw std::runtime_error("data-parallel learner " + std::to_string(rank) + ": its " + what +
                           " differs from rank 0's; start every rank with the same config and --set overrides "
                           "(only runtime.data_parallel.rank and the per-learner runtime settings may differ)");
}

}  // namespace

void require_same_run(const proto::RunConfig& mine, const proto::RunConfig& rank0, int rank) {
  const auto& a = mine.runtime();
  const auto& b = rank0.runtime();
  if (a.total_env_steps() != b.total_env_steps()) differs("runtime.total_env_steps", rank);
  if (a.max_policy_lag() != b.max_policy_lag()) differs("runtime.max_policy_lag", rank);
  if (a.data_parallel().world_size() != b.data_parallel().world_size()) {
    differs("runtime.data_parallel.world_size", rank);
  }
  proto::RunConfig x = mine, y = rank0;
  x.clear_runtime();
  y.clear_runtime();
  if (config::to_text(x) != config::to_text(y)) differs("config (outside runtime)", rank);
}

BatchAgreement agree_on_batch(methods::LearnerGroup& group, const BatchSummary& local) {
  const int world = group.world_size();
  // [stop, envs, lag_sum, episodes of rank 0, ..., episodes of rank W-1]
  std::vector<double> head(3 + world, 0.0);
  head[0] = local.stop ? 1.0 : 0.0;
  head[1] = local.envs;
  head[2] = local.lag_sum;
  head[3 + group.rank()] = static_cast<double>(local.episodes.size());
  group.sum(head.data(), static_cast<int64_t>(head.size()));
  BatchAgreement a;
  a.stop = head[0] > 0;
  a.envs = head[1];
  a.lag_sum = head[2];
  for (int r = 0; r < world; ++r) a.episodes_per_rank.push_back(static_cast<size_t>(head[3 + r]));
  return a;
}

std::vector<rollout::EpisodeRecord> combine_after_update(methods::LearnerGroup& group,
                                                         const BatchAgreement& agreement,
                                                         const BatchSummary& local, methods::Metrics& metrics) {
  size_t total = 0, offset = 0;
  for (int r = 0; r < group.world_size(); ++r) {
    if (r < group.rank()) offset += agreement.episodes_per_rank[r];
    total += agreement.episodes_per_rank[r];
  }
  // [metrics weighted by this rank's share, then 3 values per episode]: each
  // rank writes its episodes at its offset, so the sum holds every rank's.
  const double weight = local.envs / agreement.envs;
  const size_t m = metrics.size();
  std::vector<double> values(m + 3 * total, 0.0);
  for (size_t i = 0; i < m; ++i) values[i] = weight * metrics[i].second;
  for (size_t i = 0; i < local.episodes.size(); ++i) {
    const auto& e = local.episodes[i];
    double* at = values.data() + m + 3 * (offset + i);
    at[0] = e.episode_return;
    at[1] = e.length;
    at[2] = e.success ? 1.0 : 0.0;
  }
  group.sum(values.data(), static_cast<int64_t>(values.size()));
  for (size_t i = 0; i < m; ++i) metrics[i].second = values[i];
  std::vector<rollout::EpisodeRecord> episodes(total);
  for (size_t i = 0; i < total; ++i) {
    const double* at = values.data() + m + 3 * i;
    episodes[i].episode_return = static_cast<float>(at[0]);
    episodes[i].length = static_cast<int32_t>(at[1]);
    episodes[i].success = at[2] > 0.5;
  }
  return episodes;
}

}  // namespace irvic::learner
