#include <cmath>

#include "common/config/validation.h"
#include "common/methods/method_configs.h"

namespace irvic::methods {

using config::require;

namespace {

void validate_goal_config(const proto::RunConfig& c) {
  require(c.method().goal().hidden() > 0, "method.goal.hidden", "must be positive");
  require(std::isfinite(c.method().goal().reward_scale()), "method.goal.reward_scale", "must be finite");
  require(c.env().goal(), "env.goal", "the goal policy needs a goal (env.goal = true)");
  const auto& b = c.method().goal().bonus();
  require(std::isfinite(b.kappa()) && b.kappa() >= 0, "method.goal.bonus.kappa", "must be >= 0");
  require(std::isfinite(b.heuristic_kappa()) && b.heuristic_kappa() >= 0, "method.goal.bonus.heuristic_kappa",
          "must be >= 0");
  const bool pretrained = b.kind() == proto::BonusConfig::IRVIC || b.kind() == proto::BonusConfig::DIAYN ||
                          b.kind() == proto::BonusConfig::INFOBOT;
  require(!pretrained || !b.pretrained_run().empty(), "method.goal.bonus.pretrained_run",
          "must name the pretraining run directory for an IRVIC, DIAYN or INFOBOT bonus");
  require(b.random_options() >= 1 && b.random_options() <= 32, "method.goal.bonus.random_options",
          "must be in [1, 32]");
  require(b.random_hidden() > 0 && b.random_z_dim() > 0, "method.goal.bonus.random_hidden",
          "random_hidden and random_z_dim must be positive");
}

}  // namespace

const MethodConfigEntry& goal_config_entry() {
  static const MethodConfigEntry entry{validate_goal_config, true, {}};
  return entry;
}

}  // namespace irvic::methods
