// Option discovery (VIC, IR-VIC, DIAYN): its artifact, the option encoder and
// policy with the learned option count K, serves the IRVIC, DIAYN and
// RANDOM_NETWORK transfer bonuses.
#include <stdexcept>

#include "common/methods/options/option_bonus_models.h"
#include "common/methods/options/option_discovery.h"
#include "common/methods/options/option_schedules.h"
#include "common/methods/registry.h"

namespace irvic::methods {

const MethodEntry& options_entry() {
  static const MethodEntry entry{
      proto::MethodConfig::kOptions,
      "option-discovery",
      [](const proto::RunConfig& config, int num_envs, uint64_t seed,
         const bonus::FrozenModel*) -> std::unique_ptr<ActorPolicy> {
        return std::make_unique<OptionActorPolicy>(config, num_envs, seed);
      },
      [](const proto::RunConfig& config, LearnerGroup* group) -> std::unique_ptr<LearnerMethod> {
        // Config validation refuses world_size > 1 for option discovery first.
        if (group) throw std::invalid_argument("option discovery has no data-parallel learners: use world_size 1");
        return std::make_unique<OptionLearner>(config);
      },
      [](const proto::RunConfig& source, const MethodState& state) -> std::vector<NamedArray> {
        OptionCurriculum curriculum(source.method().options());
        curriculum.restore(state);
        return {{"options", {1}, {static_cast<float>(curriculum.num_options())}}};
      },
      [](const proto::BonusConfig& config, const bonus::FrozenModel& frozen,
         const env::ObservationLayout& layout) -> std::unique_ptr<bonus::StateBonusModel> {
        return bonus::make_option_bonus_model(config, frozen, layout);
      },
  };
  return entry;
}

}  // namespace irvic::methods
