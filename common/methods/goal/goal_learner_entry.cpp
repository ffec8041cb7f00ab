// The goal-conditioned A2C of transfer, the learner's side.
#include "common/methods/goal/goal_a2c.h"
#include "common/methods/learner_registry.h"

namespace irvic::methods {

const LearnerEntry& goal_learner_entry() {
  static const LearnerEntry entry{
      proto::MethodConfig::kGoal,
      [](const proto::RunConfig& config, LearnerGroup* group) -> std::unique_ptr<LearnerMethod> {
        return std::make_unique<GoalLearner>(config, group);
      },
      nullptr,
  };
  return entry;
}

}  // namespace irvic::methods
