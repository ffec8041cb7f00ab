#include "common/methods/learner_registry.h"

#include <stdexcept>

namespace irvic::methods {

const LearnerEntry& learner_entry(proto::MethodConfig::MethodCase method) {
#define IRVIC_LEARNER_CASE(method_case, name) \
  if (method == proto::MethodConfig::method_case) return name##_learner_entry();
  IRVIC_METHODS(IRVIC_LEARNER_CASE)
#undef IRVIC_LEARNER_CASE
  throw std::invalid_argument("config field method: no method chosen");
}

std::unique_ptr<LearnerMethod> make_learner_method(const proto::RunConfig& config, LearnerGroup* group) {
  return learner_entry(config.method().method_case()).make_learner(config, group);
}

}  // namespace irvic::methods
