#include "common/methods/method_configs.h"

#include "common/config/validation.h"

namespace irvic::methods {

void validate_method_config(const proto::RunConfig& config) {
  switch (config.method().method_case()) {
    case proto::MethodConfig::kGoal:
      return validate_goal_config(config);
    case proto::MethodConfig::kOptions:
      return validate_options_config(config);
    case proto::MethodConfig::kInfobot:
      return validate_infobot_config(config);
    case proto::MethodConfig::METHOD_NOT_SET:
      break;
  }
  config::bad("method", "no method chosen");
}

}  // namespace irvic::methods
