#include "common/methods/learner_registry.h"

#include <stdexcept>

namespace irvic::methods {

const LearnerEntry& learner_entry(proto::MethodConfig::MethodCase method) {
  switch (method) {
    case proto::MethodConfig::kGoal:
      return goal_learner_entry();
    case proto::MethodConfig::kOptions:
      return options_learner_entry();
    case proto::MethodConfig::kInfobot:
      return infobot_learner_entry();
    case proto::MethodConfig::METHOD_NOT_SET:
      break;
  }
  throw std::invalid_argument("config field method: no method chosen");
}

std::unique_ptr<LearnerMethod> make_learner_method(const proto::RunConfig& config, LearnerGroup* group) {
  return learner_entry(config.method().method_case()).make_learner(config, group);
}

}  // namespace irvic::methods
