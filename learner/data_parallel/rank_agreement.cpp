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

BatchSummary agree_on_batch(methods::LearnerGroup& group, const BatchSummary& local) {
  const int world = group.world_size();
  // [stop, envs, lag_sum, episodes of rank 0, ..., episodes of rank W-1]
  std::vector<double> head(3 + world, 0.0);
  head[0] = local.stop ? 1.0 : 0.0;
  head[1] = local.envs;
  head[2] = local.lag_sum;
  head[3 + group.rank()] = static_cast<double>(local.episodes.size());
  group.sum(head.data(), static_cast<int64_t>(head.size()));

  BatchSummary all;
  all.stop = head[0] > 0;
  all.envs = head[1];
  all.lag_sum = head[2];
  size_t total = 0, offset = 0;
  for (int r = 0; r < world; ++r) {
    const auto n = static_cast<size_t>(head[3 + r]);
    if (r < group.rank()) offset += n;
    total += n;
  }
  if (total == 0) return all;
  // Each rank writes its episodes at its offset; the sum is every rank's.
  std::vector<double> episodes(3 * total, 0.0);
  for (size_t i = 0; i < local.episodes.size(); ++i) {
    const auto& e = local.episodes[i];
    episodes[3 * (offset + i)] = e.episode_return;
    episodes[3 * (offset + i) + 1] = e.length;
    episodes[3 * (offset + i) + 2] = e.success ? 1.0 : 0.0;
  }
  group.sum(episodes.data(), static_cast<int64_t>(episodes.size()));
  all.episodes.resize(total);
  for (size_t i = 0; i < total; ++i) {
    all.episodes[i].episode_return = static_cast<float>(episodes[3 * i]);
    all.episodes[i].length = static_cast<int32_t>(episodes[3 * i + 1]);
    all.episodes[i].success = episodes[3 * i + 2] > 0.5;
  }
  return all;
}

void average_metrics(methods::LearnerGroup& group, methods::Metrics& metrics, double weight) {
  std::vector<double> values(metrics.size());
  for (size_t i = 0; i < metrics.size(); ++i) values[i] = weight * metrics[i].second;
  group.sum(values.data(), static_cast<int64_t>(values.size()));
  for (size_t i = 0; i < metrics.size(); ++i) metrics[i].second = values[i];
}

}  // namespace irvic::learner
