// Option discovery (VIC, IR-VIC, DIAYN), the actor's side: its artifact, the
// option encoder and policy with the learned option count K, serves the
// IRVIC, DIAYN and RANDOM_NETWORK transfer bonuses.
#include "common/methods/options/option_actor_policy.h"
#include "common/methods/options/option_bonus_models.h"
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
      [](const proto::BonusConfig& config, const bonus::FrozenModel& frozen,
         const env::ObservationLayout& layout) -> std::unique_ptr<bonus::StateBonusModel> {
        return bonus::make_option_bonus_model(config, frozen, layout);
      },
  };
  return entry;
}

}  // namespace irvic::methods
