// InfoBot, the learner's side: its frozen model carries nothing beyond the
// artifact's parameters.
#include "common/methods/infobot/infobot.h"
#include "common/methods/learner_registry.h"

namespace irvic::methods {

const LearnerEntry& infobot_learner_entry() {
  static const LearnerEntry entry{
      proto::MethodConfig::kInfobot,
      [](const proto::RunConfig& config, LearnerGroup* group) -> std::unique_ptr<LearnerMethod> {
        return std::make_unique<InfoBotLearner>(config, group);
      },
      [](const proto::RunConfig&, const MethodState&) -> std::vector<NamedArray> { return {}; },
  };
  return entry;
}

}  // namespace irvic::methods
