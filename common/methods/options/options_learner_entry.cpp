// Option discovery, the learner's side: the frozen model of its artifact
// carries the learned option count K.
#include <stdexcept>

#include "common/methods/learner_registry.h"
#include "common/methods/options/option_restarts.h"
#include "common/methods/options/option_schedules.h"

namespace irvic::methods {

const LearnerEntry& options_learner_entry() {
  static const LearnerEntry entry{
      proto::MethodConfig::kOptions,
      [](const proto::RunConfig& config, LearnerGroup* group) -> std::unique_ptr<LearnerMethod> {
        // Config validation refuses world_size > 1 for option discovery first.
        if (group) throw std::invalid_argument("option discovery has no data-parallel learners: use world_size 1");
        return std::make_unique<RestartingOptionLearner>(config);
      },
      [](const proto::RunConfig& source, const MethodState& state) -> std::vector<NamedArray> {
        OptionCurriculum curriculum(source.method().options());
        curriculum.restore(state);
        return {{"options", {1}, {static_cast<float>(curriculum.num_options())}}};
      },
  };
  return entry;
}

}  // namespace irvic::methods
