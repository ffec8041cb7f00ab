#include "common/bonus/exploration_bonus.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/bonus/heuristic_cells.h"

namespace irvic::bonus {

ExplorationBonus::ExplorationBonus(const proto::BonusConfig& config, std::unique_ptr<StateBonusModel> model)
    : config_(config),
      model_(std::move(model)),
      before_action_(config.scored_on() == proto::BonusConfig::BEFORE_ACTION) {}

void ExplorationBonus::mark_cells(const env::VectorEnv& envs, int i) {
  mark_doorways_and_corners(envs.env(i).world().grid(),
                            heuristic_cells_.data() + static_cast<size_t>(i) * width_ * height_);
}

void ExplorationBonus::start(const env::VectorEnv& envs) {
  const int n = envs.num_envs();
  width_ = envs.env(0).world().grid().width();
  height_ = envs.env(0).world().grid().height();
  counts_ = std::make_unique<EpisodeVisitCounts>(n, width_, height_);
  if (config_.kind() == proto::BonusConfig::HEURISTIC) {
    heuristic_cells_.assign(static_cast<size_t>(n) * width_ * height_, 0);
    for (int i = 0; i < n; ++i) mark_cells(envs, i);
  }
  observations_.assign(static_cast<size_t>(n) * envs.observation_size(), 0.0f);
  values_.assign(static_cast<size_t>(n), 1.0f);
  ended_.reserve(static_cast<size_t>(n));
  final_values_.assign(static_cast<size_t>(n), 0.0f);
  if (model_) {
    const std::vector<uint8_t> all(static_cast<size_t>(n), 1);
    if (before_action_) {
      model_->reset_episodes(all.data(), n);
    } else {
      model_->start_episodes(envs.observations(), all.data(), n);
    }
  }
}

void ExplorationBonus::before_step(const float* obs, int n) {
  if (model_ && before_action_) model_->compute(obs, n, values_.data());
}

void ExplorationBonus::score_reached(const env::VectorEnv& envs, bool any_reset) {
  const int n = envs.num_envs();
  const size_t obs_size = static_cast<size_t>(envs.observation_size());
  // Only where an episode ended does the reached state differ from the
  // current observation (the env was reset): copy just then.
  const float* reached = envs.observations();
  if (any_reset) {
    for (int i = 0; i < n; ++i) {
      std::memcpy(observations_.data() + i * obs_size, envs.step_end_observation(i), sizeof(float) * obs_size);
    }
    reached = observations_.data();
  }
  model_->compute(reached, n, values_.data());
}

void ExplorationBonus::score_final(const env::VectorEnv& envs) {
  const size_t obs_size = static_cast<size_t>(envs.observation_size());
  ended_.clear();
  for (int i = 0; i < envs.num_envs(); ++i) {
    if (!envs.done()[i]) continue;
    std::memcpy(observations_.data() + ended_.size() * obs_size, envs.step_end_observation(i),
                sizeof(float) * obs_size);
    ended_.push_back(i);
  }
  const int k = static_cast<int>(ended_.size());
  model_->score_final(observations_.data(), ended_.data(), k, final_values_.data());
  for (int j = 0; j < k; ++j) values_[ended_[j]] = final_values_[j];
}

void ExplorationBonus::after_step(const env::VectorEnv& envs, float* out) {
  if (!started()) start(envs);
  const int n = envs.num_envs();
  const bool any_reset = std::any_of(envs.done(), envs.done() + n, [](uint8_t d) { return d != 0; });
  if (model_) {
    if (!before_action_) {
      score_reached(envs, any_reset);
    } else if (any_reset) {
      score_final(envs);
    }
  }
  const bool heuristic = config_.kind() == proto::BonusConfig::HEURISTIC;
  for (int i = 0; i < n; ++i) {
    const int x = envs.step_end_positions()[2 * i];
    const int y = envs.step_end_positions()[2 * i + 1];
    const int visits = counts_->visit(i, x, y);
    const int c = before_action_ && envs.done()[i] ? 1 : visits;
    float kappa = config_.kappa();
    if (heuristic && heuristic_cells_[(static_cast<size_t>(i) * height_ + y) * width_ + x]) {
      kappa = config_.heuristic_kappa();
    }
    out[i] = kappa * values_[i] / std::sqrt(static_cast<float>(c));
    if (envs.done()[i]) {
      counts_->reset(i);
      if (heuristic) mark_cells(envs, i);
    }
  }
  if (model_ && any_reset) {
    if (before_action_) {
      model_->reset_episodes(envs.done(), n);
    } else {
      model_->start_episodes(envs.observations(), envs.done(), n);
    }
  }
}

}  // namespace irvic::bonus
