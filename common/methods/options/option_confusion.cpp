#include "common/methods/options/option_confusion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace irvic::methods {

double ConfusionReport::diagonal_min() const {
  double lo = NAN;
  for (int i = 0; i < num_options; ++i) {
    const double d = at(i, i);
    if (std::isfinite(d) && !(d >= lo)) lo = d;
  }
  return lo;
}

OptionConfusion::OptionConfusion(int max_options)
    : max_options_(max_options),
      sums_(static_cast<size_t>(max_options) * max_options, 0.0),
      episodes_(static_cast<size_t>(max_options), 0.0) {}

void OptionConfusion::add(int option, const float* q, int k) {
  if (option < 0 || option >= max_options_ || k > max_options_) {
    throw std::out_of_range("OptionConfusion::add: option " + std::to_string(option) + " of " + std::to_string(k) +
                            " outside the " + std::to_string(max_options_) + " slots");
  }
  double* row = &sums_[static_cast<size_t>(option) * max_options_];
  for (int j = 0; j < k; ++j) row[j] += q[j];
  episodes_[static_cast<size_t>(option)] += 1.0;
}

ConfusionReport OptionConfusion::take(int num_options) {
  ConfusionReport r;
  r.num_options = std::min(num_options, max_options_);
  const int k = r.num_options;
  r.matrix.assign(static_cast<size_t>(k) * k, NAN);
  for (int i = 0; i < k; ++i) {
    const double n = episodes_[static_cast<size_t>(i)];
    if (n <= 0) continue;
    for (int j = 0; j < k; ++j) r.matrix[static_cast<size_t>(i) * k + j] = sums_[static_cast<size_t>(i) * max_options_ + j] / n;
  }
  r.pair_confusion = NAN;
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      const double c = r.at(i, j) + r.at(j, i);
      if (std::isfinite(c) && !(c <= r.pair_confusion)) {
        r.pair_confusion = c;
        r.pair_i = i;
        r.pair_j = j;
      }
    }
  }
  std::fill(sums_.begin(), sums_.end(), 0.0);
  std::fill(episodes_.begin(), episodes_.end(), 0.0);
  return r;
}

void OptionConfusion::save(rollout::MethodState& state) const {
  state.add_values("confusion.sums", sums_);
  state.add_values("confusion.episodes", episodes_);
}

void OptionConfusion::restore(const rollout::MethodState& state) {
  // Checkpoints from before the confusion was kept start a fresh window.
  if (!state.find_values("confusion.sums")) return;
  const auto& s = state.values_of("confusion.sums");
  const auto& e = state.values_of("confusion.episodes");
  if (s.size() != sums_.size() || e.size() != episodes_.size()) {
    throw std::invalid_argument("checkpoint: the decoder confusion has another number of option slots");
  }
  sums_ = s;
  episodes_ = e;
}

MergedOptionRule::MergedOptionRule(int max_options, double threshold, int reports_needed, int cooldown_reports,
                                   double diagonal_threshold)
    : max_options_(max_options),
      threshold_(threshold),
      reports_needed_(std::max(1, reports_needed)),
      cooldown_reports_(std::max(0, cooldown_reports)),
      diagonal_threshold_(diagonal_threshold),
      streak_(static_cast<size_t>(max_options) * max_options, 0.0),
      diagonal_streak_(static_cast<size_t>(max_options), 0.0),
      cooldown_(static_cast<size_t>(max_options), 0.0) {}

int MergedOptionRule::after_report(const ConfusionReport& report) {
  if (!enabled()) return -1;
  if (report.num_options != num_options_) {
    std::fill(streak_.begin(), streak_.end(), 0.0);
    std::fill(diagonal_streak_.begin(), diagonal_streak_.end(), 0.0);
    num_options_ = report.num_options;
  }
  const int k = report.num_options;
  std::vector<bool> cooling(static_cast<size_t>(k));
  for (int o = 0; o < k; ++o) {
    cooling[o] = cooldown_[o] > 0;
    if (cooling[o]) --cooldown_[o];
  }
  int move = -1;
  double worst = -1.0;
  for (int i = 0; threshold_ > 0.0 && i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      double& s = streak_[static_cast<size_t>(i) * max_options_ + j];
      const double c = report.at(i, j) + report.at(j, i);
      s = std::isfinite(c) && c > threshold_ && !cooling[i] && !cooling[j] ? s + 1 : 0;
      if (s >= reports_needed_ && c > worst) {
        worst = c;
        // The option of the pair decoded worse goes; on a tie the later one.
        move = report.at(i, i) < report.at(j, j) ? i : j;
      }
    }
  }
  int lowest_decoded = -1;
  for (int i = 0; diagonal_threshold_ > 0.0 && i < k; ++i) {
    double& s = diagonal_streak_[static_cast<size_t>(i)];
    const double d = report.at(i, i);
    s = std::isfinite(d) && d < diagonal_threshold_ && !cooling[i] ? s + 1 : 0;
    if (s >= reports_needed_ && (lowest_decoded < 0 || d < report.at(lowest_decoded, lowest_decoded))) {
      lowest_decoded = i;
    }
  }
  return move >= 0 ? move : lowest_decoded;
}

void MergedOptionRule::forget(int option) {
  for (int o = 0; o < max_options_; ++o) {
    streak_[static_cast<size_t>(option) * max_options_ + o] = 0;
    streak_[static_cast<size_t>(o) * max_options_ + option] = 0;
  }
  std::fill(diagonal_streak_.begin(), diagonal_streak_.end(), 0.0);
  cooldown_[static_cast<size_t>(option)] = cooldown_reports_;
}

void MergedOptionRule::save(rollout::MethodState& state) const {
  state.add_values("merged_rule.streaks", streak_);
  state.add_values("merged_rule.diagonal_streaks", diagonal_streak_);
  state.add_values("merged_rule.cooldowns", cooldown_);
  state.add_count("merged_rule.num_options", static_cast<uint64_t>(num_options_));
}

void MergedOptionRule::restore(const rollout::MethodState& state) {
  if (!state.find_values("merged_rule.streaks")) return;  // older checkpoints: streaks start over
  const auto& s = state.values_of("merged_rule.streaks");
  if (s.size() != streak_.size()) {
    throw std::invalid_argument("checkpoint: the merged-option rule has another number of option slots");
  }
  streak_ = s;
  if (const auto* c = state.find_values("merged_rule.cooldowns")) {
    if (c->values.size() != cooldown_.size()) {
      throw std::invalid_argument("checkpoint: the merged-option rule has another number of option slots");
    }
    cooldown_ = c->values;
  }
  if (const auto* d = state.find_values("merged_rule.diagonal_streaks")) {
    if (d->values.size() != diagonal_streak_.size()) {
      throw std::invalid_argument("checkpoint: the merged-option rule has another number of option slots");
    }
    diagonal_streak_ = d->values;
  }
  num_options_ = static_cast<int>(state.count("merged_rule.num_options"));
}

}  // namespace irvic::methods
