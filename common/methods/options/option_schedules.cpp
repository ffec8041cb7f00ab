#include "common/methods/options/option_schedules.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace irvic::methods {
namespace {

double mean(const std::deque<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }

}  // namespace

OptionCurriculum::OptionCurriculum(const proto::OptionConfig& config)
    : config_(config), options_(config.initial_options()) {}

int OptionCurriculum::ceiling() const {
  return config_.curriculum_max_options() > 0 ? std::min(config_.curriculum_max_options(), config_.max_options())
                                              : config_.max_options();
}

bool OptionCurriculum::after_update(uint64_t update, double mean_log_q, int options_reached) {
  history_.push_back(mean_log_q);
  ++updates_at_k_;
  const auto window = static_cast<size_t>(config_.curriculum_window());
  while (history_.size() > window) history_.pop_front();
  decision_ = !config_.curriculum()                                                  ? Decision::kDisabled
              : options_ >= ceiling()                                                ? Decision::kAtCeiling
              : update % static_cast<uint64_t>(config_.curriculum_interval()) != 0 ? Decision::kNotACheck
              : history_.size() < window                                            ? Decision::kWindowFilling
                                                                                     : Decision::kBelowThreshold;
  if (decision_ != Decision::kBelowThreshold) return false;
  const bool decoded = mean(history_) > std::log(config_.curriculum_threshold());
  const auto patience = static_cast<uint64_t>(config_.curriculum_patience_updates());
  const bool stalled_one_short =
      patience > 0 && updates_at_k_ >= patience && options_ >= 3 && options_reached >= options_ - 1;
  const int slack_from = config_.curriculum_reached_slack_from_options() > 0
                             ? config_.curriculum_reached_slack_from_options()
                             : config_.initial_options() + 1;
  const int slack = options_ >= slack_from ? config_.curriculum_reached_slack() : 0;
  const bool all_reached = config_.curriculum_when_all_reached() && options_reached >= options_ - slack;
  if (!decoded && !stalled_one_short && !all_reached) return false;
  const int grown = config_.curriculum_growth_options() > 0 ? options_ + config_.curriculum_growth_options()
                                                            : static_cast<int>(1.5 * options_ + 1);
  options_ = std::min(grown, ceiling());
  restart_window();  // the next decision judges the new K only
  decision_ = Decision::kGrew;
  return true;
}

double OptionCurriculum::window_mean_log_q() const { return history_.empty() ? NAN : mean(history_); }

void OptionCurriculum::restart_window() {
  history_.clear();
  updates_at_k_ = 0;
}

void OptionCurriculum::save(rollout::MethodState& state) const {
  state.add_count("curriculum.options", static_cast<uint64_t>(options_));
  state.add_values("curriculum.history", history_);
  state.add_count("curriculum.updates_at_k", updates_at_k_);
}

void OptionCurriculum::restore(const rollout::MethodState& state) {
  if (state.find_count("curriculum.options")) {
    options_ = static_cast<int>(state.count("curriculum.options"));
    const auto& h = state.values_of("curriculum.history");
    history_.assign(h.begin(), h.end());
    updates_at_k_ = state.find_count("curriculum.updates_at_k") ? state.count("curriculum.updates_at_k") : 0;
    return;
  }
  const auto& s = state.array("curriculum").values;  // [K, history...]
  if (s.empty()) throw std::invalid_argument("checkpoint: empty curriculum state");
  options_ = static_cast<int>(s[0]);
  history_.assign(s.begin() + 1, s.end());
}

BetaSchedule::BetaSchedule(const proto::OptionConfig& config) : config_(config) {}

bool BetaSchedule::noise_on() const {
  if (config_.objective() == proto::OptionConfig::DIAYN) return false;
  return config_.beta_schedule().kind() != proto::BetaScheduleConfig::REFERENCE || gate_opened_at_ > 0;
}

double BetaSchedule::beta(uint64_t updates, uint64_t episodes) const {
  const double target = config_.objective() == proto::OptionConfig::DIAYN ? 0.0 : config_.beta();
  if (target <= 0.0) return 0.0;
  const auto& s = config_.beta_schedule();
  switch (s.kind()) {
    case proto::BetaScheduleConfig::CONSTANT:
      return target;
    case proto::BetaScheduleConfig::PAPER: {
      if (episodes < static_cast<uint64_t>(s.delay_episodes())) return 0.0;
      const double ramp = std::max<double>(1.0, static_cast<double>(s.ramp_episodes()));
      return target * std::min(1.0, static_cast<double>(episodes - s.delay_episodes()) / ramp);
    }
    case proto::BetaScheduleConfig::REFERENCE: {
      if (gate_opened_at_ == 0) return 0.0;
      const uint64_t on = gate_opened_at_ + static_cast<uint64_t>(s.delay_updates());
      if (updates < on) return 0.0;
      const double ramp = std::max<double>(1.0, s.ramp_updates());
      const double b = target * std::min(1.0, static_cast<double>(updates - on) / ramp);
      return std::max<double>(b, std::min<double>(s.floor(), target));
    }
  }
  return target;
}

void BetaSchedule::after_update(uint64_t update, double empowerment) {
  const auto& s = config_.beta_schedule();
  if (s.kind() != proto::BetaScheduleConfig::REFERENCE || gate_opened_at_ > 0) return;
  empowerment_.push_back(empowerment);
  const auto window = static_cast<size_t>(s.gate_window_updates());
  while (empowerment_.size() > window) empowerment_.pop_front();
  if (update % static_cast<uint64_t>(s.gate_check_interval()) == 0 && empowerment_.size() >= window &&
      mean(empowerment_) > s.gate_empowerment()) {
    gate_opened_at_ = update;
    empowerment_.clear();
  }
}

void BetaSchedule::save(rollout::MethodState& state) const {
  state.add_count("beta_schedule.gate_opened_at", gate_opened_at_);
  state.add_values("beta_schedule.empowerment", empowerment_);
}

void BetaSchedule::restore(const rollout::MethodState& state) {
  if (state.find_count("beta_schedule.gate_opened_at")) {
    gate_opened_at_ = state.count("beta_schedule.gate_opened_at");
    const auto& e = state.values_of("beta_schedule.empowerment");
    empowerment_.assign(e.begin(), e.end());
    return;
  }
  const auto& s = state.array("beta_schedule").values;  // [gate opened at, empowerment...]
  if (s.empty()) throw std::invalid_argument("checkpoint: empty beta schedule state");
  gate_opened_at_ = static_cast<uint64_t>(s[0]);
  empowerment_.assign(s.begin() + 1, s.end());
}

}  // namespace irvic::methods
