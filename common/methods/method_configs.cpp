#include "common/methods/method_configs.h"

#include <algorithm>

#include "common/config/validation.h"

namespace irvic::methods {

const MethodConfigEntry& method_config_entry(proto::MethodConfig::MethodCase method) {
#define IRVIC_CONFIG_CASE(method_case, name) \
  if (method == proto::MethodConfig::method_case) return name##_config_entry();
  IRVIC_METHODS(IRVIC_CONFIG_CASE)
#undef IRVIC_CONFIG_CASE
  config::bad("method", "no method chosen");
}

void validate_method_config(const proto::RunConfig& config) {
  method_config_entry(config.method().method_case()).validate(config);
}

bool goal_driven(const proto::RunConfig& config) {
  return method_config_entry(config.method().method_case()).goal_driven;
}

proto::MethodConfig::MethodCase bonus_source_method(proto::BonusConfig::Kind kind) {
#define IRVIC_BONUS_SOURCE(method_case, name)                                   \
  {                                                                             \
    const auto& kinds = name##_config_entry().bonus_kinds;                      \
    if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) {           \
      return proto::MethodConfig::method_case;                                  \
    }                                                                           \
  }
  IRVIC_METHODS(IRVIC_BONUS_SOURCE)
#undef IRVIC_BONUS_SOURCE
  return proto::MethodConfig::METHOD_NOT_SET;
}

}  // namespace irvic::methods
