#include "common/methods/infobot/infobot_bonus.h"

#include <algorithm>
#include <stdexcept>

#include "common/config/run_config.h"

namespace irvic::bonus {
namespace {
const proto::InfoBotConfig& infobot_config(const FrozenModel& frozen) {
  if (!frozen.source.method().has_infobot()) {
    throw std::invalid_argument("the INFOBOT bonus needs an InfoBot pretraining run (its method is not infobot)");
  }
  return frozen.source.method().infobot();
}
}  // namespace

InfoBotBonus::InfoBotBonus(const FrozenModel& frozen, const env::ObservationLayout& layout)
    : layout_(layout),
      forward_(layout, infobot_config(frozen).hidden(), infobot_config(frozen).z_dim()),
      gates_cache_(view_and_direction_floats(layout), 32 << 20, 3 * infobot_config(frozen).hidden()) {
  const int source_view = config::env_spec(frozen.source).view_size;
  if (source_view != layout.view_size) {
    throw std::invalid_argument("the frozen InfoBot was trained on a " + std::to_string(source_view) + "x" +
                                std::to_string(source_view) + " view, this run uses " +
                                std::to_string(layout.view_size) + "x" + std::to_string(layout.view_size));
  }
  if ("infobot:" + forward_.signature() != frozen.signature) {
    throw std::invalid_argument("the frozen InfoBot's parameters do not match the network its config builds");
  }
  forward_.load(frozen.parameters.data(), static_cast<int64_t>(frozen.parameters.size()));
}

void InfoBotBonus::ensure_envs(int n) {
  if (state_.rows() != n) state_ = inference::Matrix::Zero(n, forward_.hidden());
}

void InfoBotBonus::score(const float* obs, int k, const inference::Matrix& h, float* out) {
  forward_.code(obs, k, h, mu_, sigma_);
  inference::kl_to_standard_normal(mu_, sigma_, out);
}

void InfoBotBonus::advance(const float* obs, int k, inference::Matrix& h) {
  const int gate_width = 3 * forward_.hidden();
  const auto obs_size = static_cast<size_t>(layout_.size);
  gates_.resize(k, gate_width);
  misses_.clear();
  for (int r = 0; r < k; ++r) {
    if (!gates_cache_.find(obs + r * obs_size, gates_.row(r).data())) misses_.push_back(r);
  }
  lookups_ += k;
  hits_ += k - static_cast<int64_t>(misses_.size());
  if (!misses_.empty()) {
    const auto m = static_cast<int64_t>(misses_.size());
    miss_obs_.resize(static_cast<size_t>(m) * obs_size);
    for (int64_t j = 0; j < m; ++j) std::copy_n(obs + misses_[j] * obs_size, obs_size, miss_obs_.data() + j * obs_size);
    forward_.input_gates(miss_obs_.data(), m, miss_gates_);
    for (int64_t j = 0; j < m; ++j) {
      gates_.row(misses_[j]) = miss_gates_.row(j);
      gates_cache_.insert(miss_obs_.data() + j * obs_size, miss_gates_.row(j).data());
    }
  }
  forward_.advance_from_gates(gates_, h);
}

void InfoBotBonus::start_episodes(const float* obs, const uint8_t* starting, int n) {
  ensure_envs(n);
  rows_.clear();
  for (int i = 0; i < n; ++i) {
    if (starting[i]) rows_.push_back(i);
  }
  if (rows_.empty()) return;
  const auto k = static_cast<int64_t>(rows_.size());
  rows_obs_.resize(static_cast<size_t>(k * layout_.size));
  for (int64_t r = 0; r < k; ++r) {
    std::copy_n(obs + static_cast<size_t>(rows_[r]) * layout_.size, layout_.size, rows_obs_.data() + r * layout_.size);
  }
  rows_state_.setZero(k, forward_.hidden());
  advance(rows_obs_.data(), static_cast<int>(k), rows_state_);
  for (int64_t r = 0; r < k; ++r) state_.row(rows_[r]) = rows_state_.row(r);
}

void InfoBotBonus::score_final(const float* obs, const int* env_index, int k, float* out) {
  if (k == 0) return;
  rows_state_.resize(k, forward_.hidden());
  for (int r = 0; r < k; ++r) rows_state_.row(r) = state_.row(env_index[r]);
  advance(obs, k, rows_state_);
  score(obs, k, rows_state_, out);
}

void InfoBotBonus::reset_episodes(const uint8_t* starting, int n) {
  ensure_envs(n);
  for (int i = 0; i < n; ++i) {
    if (starting[i]) state_.row(i).setZero();
  }
}

void InfoBotBonus::compute(const float* obs, int n, float* out) {
  ensure_envs(n);
  advance(obs, n, state_);
  score(obs, n, state_, out);
}

}  // namespace irvic::bonus
