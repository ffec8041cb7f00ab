#include "learner/evaluator.h"

#include <algorithm>
#include <vector>

#include "common/config/run_config.h"
#include "common/env/seed_streams.h"
#include "common/sampling/sampler.h"

namespace irvic::learner {

uint64_t final_test_seed(const proto::RunConfig& config) { return env::seed_streams::final_test_actions(config.seed()); }

Evaluator::Evaluator(const proto::RunConfig& config, env::LayoutSplit split)
    : Evaluator(config, config::evaluation_layout_choice(config, split)) {
  env_seed_ = env::seed_streams::evaluation_envs(config_.seed(), static_cast<int>(split));
}

Evaluator::Evaluator(const proto::RunConfig& config, const env::LayoutChoice& layouts)
    : config_(config), layouts_(layouts), env_seed_(env::seed_streams::listed_evaluation_envs(config.seed())) {
  // The task itself: no random cut-off (a training device, transfer_gap.md D10).
  config_.mutable_env()->set_random_cutoff_prob(0.0f);
  // The policy acts without the bonus: it needs neither the frozen model nor counts.
  if (config_.method().has_goal()) config_.mutable_method()->mutable_goal()->mutable_bonus()->set_kind(proto::BonusConfig::NONE);
}

EvaluationResult Evaluator::run(const methods::ParameterView& parameters, uint64_t seed) const {
  const int n = config_.evaluation().episodes();
  sampling::SamplerOptions so;
  so.num_envs = n;
  so.layouts = layouts_;
  so.env_seed = env_seed_;
  so.policy_seed = seed;
  sampling::Sampler sampler(config_, so);
  sampler.policy().set_parameters(parameters);
  sampler.begin();
  const env::VectorEnv& envs = sampler.envs();

  std::vector<uint8_t> finished(static_cast<size_t>(n), 0);
  // Rooms are copied at the start: a finished env is reset onto another layout.
  std::vector<std::vector<env::Room>> rooms(static_cast<size_t>(n));
  std::vector<int> furthest_room(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    rooms[i] = envs.env(i).layout().rooms;
    furthest_room[i] = env::room_index(rooms[i], {envs.positions()[2 * i], envs.positions()[2 * i + 1]});
  }
  EvaluationResult r;
  r.episodes = n;
  int remaining = n;
  while (remaining > 0) {
    sampler.step();
    for (int i = 0; i < n; ++i) {
      if (finished[i]) continue;
      const env::Vec2 end{envs.step_end_positions()[2 * i], envs.step_end_positions()[2 * i + 1]};
      furthest_room[i] = std::max(furthest_room[i], env::room_index(rooms[i], end));
      if (!envs.done()[i]) continue;
      finished[i] = 1;
      r.rooms_reached += furthest_room[i] + 1;
      --remaining;
      r.success_rate += envs.terminated()[i] && envs.rewards()[i] > 0.0f ? 1.0 : 0.0;
      r.average_return += envs.episode_returns()[i];
      r.episode_length += envs.episode_lengths()[i];
    }
  }
  r.success_rate /= n;
  r.average_return /= n;
  r.episode_length /= n;
  r.rooms_reached /= n;
  return r;
}

}  // namespace irvic::learner
