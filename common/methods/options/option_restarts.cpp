#include "common/methods/options/option_restarts.h"

#include <spdlog/spdlog.h>

namespace irvic::methods {

uint64_t restart_seed(uint64_t run_seed, uint64_t restarts) {
  if (restarts == 0) return run_seed;
  // splitmix64 of (seed, attempt): no attempt of one seed takes another seed's first.
  uint64_t z = run_seed + 0x9E3779B97F4A7C15ULL * (restarts + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

RestartingOptionLearner::RestartingOptionLearner(const proto::RunConfig& config) : config_(config) { start_attempt(); }

void RestartingOptionLearner::start_attempt() {
  proto::RunConfig attempt_config = config_;
  attempt_config.set_seed(restart_seed(config_.seed(), restarts_));
  attempt_.reset();  // one set of networks at a time
  attempt_ = std::make_unique<OptionLearner>(attempt_config);
}

Metrics RestartingOptionLearner::update(const Batch& batch) {
  Metrics m = attempt_->update(batch);
  const auto& options = config_.method().options();
  const uint64_t limit = static_cast<uint64_t>(options.restart_unless_ceiling_within_updates());
  const bool restart = limit > 0 && restarts_ < static_cast<uint64_t>(options.max_restarts()) &&
                       attempt_->updates() >= limit && attempt_->num_options() < attempt_->ceiling();
  if (restart) {
    spdlog::info("option discovery starts over (restart {} of {}): K {} after {} updates, under the ceiling {}",
                 restarts_ + 1, options.max_restarts(), attempt_->num_options(), attempt_->updates(),
                 attempt_->ceiling());
    ++restarts_;
    start_attempt();
    restarted_ = true;
  }
  m.push_back({"option_restarts", static_cast<double>(restarts_)});
  return m;
}

bool RestartingOptionLearner::checkpoint_requested() {
  const bool attempt_asks = attempt_->checkpoint_requested();
  const bool r = restarted_ || attempt_asks;
  restarted_ = false;
  return r;
}

MethodState RestartingOptionLearner::checkpoint_state() const {
  MethodState s = attempt_->checkpoint_state();
  s.add_count("options.restarts", restarts_);
  return s;
}

void RestartingOptionLearner::restore(const std::vector<float>& parameters, const MethodState& state) {
  const uint64_t restarts = state.find_count("options.restarts") ? state.count("options.restarts") : 0;
  if (restarts != restarts_) {
    restarts_ = restarts;
    start_attempt();
  }
  attempt_->restore(parameters, state);
}

}  // namespace irvic::methods
