#include "common/methods/registry.h"

#include <stdexcept>
#include <string>

namespace irvic::methods {

const MethodEntry& method_entry(proto::MethodConfig::MethodCase method) {
#define IRVIC_ENTRY_CASE(method_case, name) \
  if (method == proto::MethodConfig::method_case) return name##_entry();
  IRVIC_METHODS(IRVIC_ENTRY_CASE)
#undef IRVIC_ENTRY_CASE
  throw std::invalid_argument("config field method: no method chosen");
}

std::unique_ptr<ActorPolicy> make_actor_policy(const proto::RunConfig& config, int num_envs, uint64_t seed,
                                               const bonus::FrozenModel* frozen) {
  return method_entry(config.method().method_case()).make_actor_policy(config, num_envs, seed, frozen);
}

std::unique_ptr<bonus::StateBonusModel> make_state_bonus_model(const proto::BonusConfig& config,
                                                               const bonus::FrozenModel* frozen,
                                                               const env::ObservationLayout& layout) {
  const auto source = bonus_source_method(config.kind());
  if (source == proto::MethodConfig::METHOD_NOT_SET) return nullptr;
  if (!frozen) {
    throw std::invalid_argument("the " + proto::BonusConfig::Kind_Name(config.kind()) +
                                " bonus needs a frozen model, and the learner sent none");
  }
  const MethodEntry& entry = method_entry(source);
  if (!entry.make_state_bonus) {
    throw std::logic_error(std::string("bonus_source_method names the ") + entry.label +
                           " method, which serves no bonus");
  }
  return entry.make_state_bonus(config, *frozen, layout);
}

}  // namespace irvic::methods
