#include <cmath>

#include "common/config/validation.h"
#include "common/methods/method_configs.h"

namespace irvic::methods {

using config::require;

namespace {

void validate_options_config(const proto::RunConfig& c) {
  const auto& o = c.method().options();
  require(o.hidden() > 0, "method.options.hidden", "must be positive");
  require(o.z_dim() > 0, "method.options.z_dim", "must be positive");
  require(o.max_options() >= 2 && o.max_options() <= 1024, "method.options.max_options", "must be in [2, 1024]");
  require(o.initial_options() >= 1 && o.initial_options() <= o.max_options(), "method.options.initial_options",
          "must be in [1, max_options]");
  require(std::isfinite(o.beta()) && o.beta() >= 0, "method.options.beta", "must be >= 0");
  require(o.curriculum_threshold() > 0 && o.curriculum_threshold() < 1, "method.options.curriculum_threshold",
          "must be in (0, 1)");
  require(o.curriculum_interval() > 0, "method.options.curriculum_interval", "must be positive");
  require(o.curriculum_window() > 0, "method.options.curriculum_window", "must be positive");
  require(o.curriculum_patience_updates() >= 0, "method.options.curriculum_patience_updates",
          "must be >= 0 (0: the VALOR rule only)");
  require(o.curriculum_reached_slack_from_options() >= 0, "method.options.curriculum_reached_slack_from_options",
          "must be >= 0 (0: from initial_options + 1)");
  require(o.curriculum_growth_options() >= 0, "method.options.curriculum_growth_options",
          "must be >= 0 (0: VALOR's K = int(1.5 K + 1))");
  require(o.curriculum_max_options() == 0 ||
              (o.curriculum_max_options() >= o.initial_options() && o.curriculum_max_options() <= o.max_options()),
          "method.options.curriculum_max_options", "must be 0 (max_options) or in [initial_options, max_options]");
  require(std::isfinite(o.merged_option_threshold()) && o.merged_option_threshold() >= 0 &&
              o.merged_option_threshold() < 2,
          "method.options.merged_option_threshold", "must be in [0, 2) (C_ij + C_ji is at most 2; 0: off)");
  require(std::isfinite(o.merged_option_diagonal_threshold()) && o.merged_option_diagonal_threshold() >= 0 &&
              o.merged_option_diagonal_threshold() < 1,
          "method.options.merged_option_diagonal_threshold", "must be in [0, 1) (C_ii is a probability; 0: off)");
  require(o.merged_option_reports() > 0, "method.options.merged_option_reports", "must be positive");
  require(o.merged_option_moves_at_ceiling() >= -1, "method.options.merged_option_moves_at_ceiling",
          "must be >= 0, or -1 for no limit");
  require(o.merged_option_cooldown_reports() >= 0, "method.options.merged_option_cooldown_reports", "must be >= 0");
  require(o.curriculum_reached_slack() >= 0 && o.curriculum_reached_slack() < o.initial_options() + 1,
          "method.options.curriculum_reached_slack", "must be in [0, initial_options]");
  require(o.curriculum_reached_slack() == 0 || o.curriculum_when_all_reached(), "method.options.curriculum_reached_slack",
          "applies to curriculum_when_all_reached: set that too, or leave the slack at 0");
  require(std::isfinite(o.disagreement_bonus()) && o.disagreement_bonus() >= 0, "method.options.disagreement_bonus",
          "must be >= 0 (0: off)");
  require(o.disagreement_members() >= 2 && o.disagreement_members() <= 64, "method.options.disagreement_members",
          "must be in [2, 64]: a disagreement needs at least two decoders");
  require(o.disagreement_bonus() == 0 || o.objective() != proto::OptionConfig::DIAYN,
          "method.options.disagreement_bonus",
          "is paid at the option episode's final state, which DIAYN's per-step decoder does not judge: set it to 0");
  require(o.restart_unless_ceiling_within_updates() >= 0, "method.options.restart_unless_ceiling_within_updates",
          "must be >= 0 (0: off)");
  require(o.max_restarts() >= 0, "method.options.max_restarts", "must be >= 0");
  require(o.accuracy_window_episodes() > 0, "method.options.accuracy_window_episodes", "must be positive");
  require(o.beta_schedule().gate_window_updates() > 0, "method.options.beta_schedule.gate_window_updates",
          "must be positive");
  require(o.beta_schedule().gate_check_interval() > 0, "method.options.beta_schedule.gate_check_interval",
          "must be positive");
  require(std::isfinite(o.entropy_loss_after_gate()) && o.entropy_loss_after_gate() >= 0,
          "method.options.entropy_loss_after_gate", "must be >= 0");
  require(o.entropy_loss_after_gate() == 0 || (o.objective() != proto::OptionConfig::DIAYN &&
                                               o.beta_schedule().kind() == proto::BetaScheduleConfig::REFERENCE),
          "method.options.entropy_loss_after_gate",
          "starts at the gate of the REFERENCE beta schedule, which DIAYN and the other schedules do not have: "
          "set it to 0 there (a2c.entropy_loss_coef gives an entropy loss from the start)");
  require(c.a2c().off_policy_correction() != proto::A2CConfig::VTRACE, "a2c.off_policy_correction",
          "VTRACE is for goal-driven runs (goal, InfoBot): option discovery's VIC reward is one per-episode return "
          "added undiscounted to every step, outside V-trace's per-step recursion; use TRUNCATED_IS");
  require(!c.env().goal(), "env.goal", "option discovery runs without a goal (env.goal = false)");
  require(c.env().max_steps() == c.a2c().rollout_steps(), "a2c.rollout_steps",
          "must equal env.max_steps: a rollout is one option episode of H steps");
}

}  // namespace

const MethodConfigEntry& options_config_entry() {
  static const MethodConfigEntry entry{validate_options_config, false, {proto::BonusConfig::IRVIC, proto::BonusConfig::DIAYN, proto::BonusConfig::RANDOM_NETWORK}};
  return entry;
}

}  // namespace irvic::methods
