// InfoBot (Goyal et al. 2019), the actor's side: a goal policy with a goal
// bottleneck, whose artifact serves the INFOBOT transfer bonus.
#include "common/methods/infobot/infobot_actor_policy.h"
#include "common/methods/infobot/infobot_bonus.h"
#include "common/methods/registry.h"

namespace irvic::methods {

const MethodEntry& infobot_entry() {
  static const MethodEntry entry{
      proto::MethodConfig::kInfobot,
      "InfoBot",
      [](const proto::RunConfig& config, int num_envs, uint64_t seed,
         const bonus::FrozenModel*) -> std::unique_ptr<ActorPolicy> {
        return std::make_unique<InfoBotActorPolicy>(config, num_envs, seed);
      },
      [](const proto::BonusConfig&, const bonus::FrozenModel& frozen,
         const env::ObservationLayout& layout) -> std::unique_ptr<bonus::StateBonusModel> {
        return std::make_unique<bonus::InfoBotBonus>(frozen, layout);
      },
  };
  return entry;
}

}  // namespace irvic::methods
