#pragma once
// The option decoder's confusion between options, and the rule that moves one
// option of a merged pair to a fresh slot (shared/design/option_robustness.md).
// Plain C++, fed once per update, so both can be tested step by step.
//   C[i][j] = mean over the episodes of option i of q(omega = j | s_0, s_f)
// (DIAYN: q(omega = j | s_f)) since the last report. Two options whose episodes
// end in one region decode as each other: C_ij + C_ji near 1.
#include <cstdint>
#include <vector>

#include "common/rollout/method_state.h"

namespace irvic::methods {

struct ConfusionReport {
  int num_options = 0;
  std::vector<double> matrix;  // num_options x num_options; NaN rows: no episode of that option
  int pair_i = -1, pair_j = -1;  // the most confused pair (i < j): the largest C_ij + C_ji
  double pair_confusion = 0.0;   // C_ij + C_ji of that pair (NaN: fewer than two options seen)

  double at(int i, int j) const { return matrix[static_cast<size_t>(i) * num_options + j]; }
  double diagonal_min() const;
};

class OptionConfusion {
 public:
  explicit OptionConfusion(int max_options);
  // One episode of option `option`; q holds the decoder's probabilities of the first `k` slots.
  void add(int option, const float* q, int k);
  // The matrix of the first `num_options` options over the episodes added
  // since the last call; starts a new window.
  ConfusionReport take(int num_options);

  void save(rollout::MethodState& state) const;  // as "confusion.sums" and "confusion.episodes"
  void restore(const rollout::MethodState& state);

 private:
  int max_options_;
  std::vector<double> sums_;      // [max_options][max_options]
  std::vector<double> episodes_;  // [max_options]
};

// Replace a merged option: when C_ij + C_ji has stayed above `threshold` at
// `reports_needed` reports in a row, one of i, j (the one decoded worse) is
// moved to a fresh slot. Streaks restart when K changes and for every pair
// of an option that was moved, and a moved option's pairs do not count for
// the next `cooldown_reports` reports (a fresh option needs time to find a
// region before it can be judged merged).
// With `diagonal_threshold` > 0, an option whose C_ii has stayed under it at
// `reports_needed` reports in a row moves too, whatever it is confused with:
// three or four options sharing one region decode 0.1-0.35 each, and no pair
// of them passes C_ij + C_ji > 0.5. A pair's move comes first; every move
// restarts all the diagonal streaks, so the options left in the region get
// `reports_needed` reports to separate before the next one goes.
class MergedOptionRule {
 public:
  MergedOptionRule(int max_options, double threshold, int reports_needed, int cooldown_reports = 0,
                   double diagonal_threshold = 0.0);
  bool enabled() const { return threshold_ > 0.0 || diagonal_threshold_ > 0.0; }
  // After a report; returns the option to move, or -1.
  int after_report(const ConfusionReport& report);
  // The option was moved: its pairs start over, after its cooldown.
  void forget(int option);

  // As "merged_rule.streaks", "merged_rule.diagonal_streaks", "merged_rule.cooldowns"
  // and "merged_rule.num_options".
  void save(rollout::MethodState& state) const;
  void restore(const rollout::MethodState& state);

 private:
  int max_options_;
  double threshold_;
  int reports_needed_;
  int cooldown_reports_;
  double diagonal_threshold_;
  int num_options_ = 0;                 // K of the last report
  std::vector<double> streak_;          // [max_options][max_options], i < j used
  std::vector<double> diagonal_streak_;  // [max_options]
  std::vector<double> cooldown_;  // [max_options]: reports left before its pairs count again
};

}  // namespace irvic::methods
