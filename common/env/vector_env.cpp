#include "common/env/vector_env.h"

#include <stdexcept>
#include <string>

#include "common/env/view.h"

namespace irvic::env {

VectorEnv::VectorEnv(const VectorEnvOptions& options)
    : spec_(options.spec),
      encoder_(options.spec.view_size),
      pool_(options.spec, options.layouts, options.layout_cache_capacity) {
  if (options.num_envs < 1) {
    throw std::invalid_argument("num_envs must be positive, got " + std::to_string(options.num_envs));
  }
  const auto m = static_cast<size_t>(options.num_envs);
  for (size_t i = 0; i < m; ++i) {
    envs_.push_back(std::make_unique<Env>(spec_, mix_seed(options.seed, 2 * i + 1)));
    pick_rngs_.emplace_back(mix_seed(options.seed, 2 * i + 2));
  }
  running_returns_.assign(m, 0.0f);
  observations_.assign(m * static_cast<size_t>(encoder_.size()), 0.0f);
  final_observations_.assign(m * static_cast<size_t>(encoder_.size()), 0.0f);
  views_.assign(m * static_cast<size_t>(spec_.view_size * spec_.view_size), kUnseenCell);
  goals_.assign(2 * m, -1);
  rewards_.assign(m, 0.0f);
  terminated_.assign(m, 0);
  truncated_.assign(m, 0);
  done_.assign(m, 0);
  positions_.assign(2 * m, 0);
  step_end_positions_.assign(2 * m, 0);
  episode_returns_.assign(m, 0.0f);
  episode_lengths_.assign(m, 0);
}

void VectorEnv::start_episode(int i) {
  envs_[i]->reset(pool_.layout(pool_.next_seed(pick_rngs_[i])));
  running_returns_[i] = 0.0f;
}

void VectorEnv::write_observation(int i) {
  const GridWorld& world = envs_[i]->world();
  const int v = spec_.view_size;
  Cell* view = views_.data() + static_cast<size_t>(i) * v * v;
  observe_view(world.grid(), world.agent_pos(), world.agent_dir(), v, view);
  encoder_.encode(view, world.agent_dir(), world.agent_pos(), world.goal_pos(),
                  observations_.data() + static_cast<size_t>(i) * encoder_.size());
  positions_[2 * i] = world.agent_pos().x;
  positions_[2 * i + 1] = world.agent_pos().y;
  goals_[2 * i] = world.goal_pos().x;
  goals_[2 * i + 1] = world.goal_pos().y;
}

void VectorEnv::reset_all() {
  for (int i = 0; i < num_envs(); ++i) {
    start_episode(i);
    write_observation(i);
    rewards_[i] = 0.0f;
    terminated_[i] = truncated_[i] = done_[i] = 0;
    step_end_positions_[2 * i] = positions_[2 * i];
    step_end_positions_[2 * i + 1] = positions_[2 * i + 1];
  }
}

void VectorEnv::step(const int32_t* actions) {
  for (int i = 0; i < num_envs(); ++i) {
    Env& env = *envs_[i];
    const StepOutcome out = env.step(static_cast<Action>(actions[i]));
    const auto reward = static_cast<float>(out.reward);
    rewards_[i] = reward;
    terminated_[i] = out.terminated;
    truncated_[i] = out.truncated;
    const bool done = out.terminated || out.truncated;
    done_[i] = done;
    running_returns_[i] += reward;
    const Vec2 end = env.world().agent_pos();
    step_end_positions_[2 * i] = end.x;
    step_end_positions_[2 * i + 1] = end.y;
    if (done) {
      episode_returns_[i] = running_returns_[i];
      episode_lengths_[i] = env.world().step_count();
      encoder_.encode(env.world(), final_observations_.data() + static_cast<size_t>(i) * encoder_.size());
      start_episode(i);
    }
    write_observation(i);
  }
}

}  // namespace irvic::env
