// The goal-conditioned A2C of transfer (shared/design/algorithm.md section 4),
// the actor's side: its artifact is the transfer policy itself, no bonus
// source.
#include "common/methods/goal/goal_actor_policy.h"
#include "common/methods/registry.h"

namespace irvic::methods {

const MethodEntry& goal_entry() {
  static const MethodEntry entry{
      proto::MethodConfig::kGoal,
      "goal",
      [](const proto::RunConfig& config, int num_envs, uint64_t seed,
         const bonus::FrozenModel* frozen) -> std::unique_ptr<ActorPolicy> {
        return std::make_unique<GoalActorPolicy>(config, num_envs, seed, frozen);
      },
      nullptr,
  };
  return entry;
}

}  // namespace irvic::methods
