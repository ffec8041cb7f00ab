#include <cmath>

#include "common/config/validation.h"
#include "common/methods/method_configs.h"

namespace irvic::methods {

using config::require;

namespace {

void validate_infobot_config(const proto::RunConfig& c) {
  const auto& ib = c.method().infobot();
  require(ib.hidden() > 0, "method.infobot.hidden", "must be positive");
  require(ib.z_dim() > 0, "method.infobot.z_dim", "must be positive");
  require(std::isfinite(ib.reward_scale()), "method.infobot.reward_scale", "must be finite");
  require(std::isfinite(ib.beta()) && ib.beta() >= 0, "method.infobot.beta", "must be >= 0");
  require(c.env().goal(), "env.goal", "InfoBot needs a goal (env.goal = true)");
}

}  // namespace

const MethodConfigEntry& infobot_config_entry() {
  static const MethodConfigEntry entry{validate_infobot_config, true, {proto::BonusConfig::INFOBOT}};
  return entry;
}

}  // namespace irvic::methods
