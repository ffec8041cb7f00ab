#pragma once
// The actor's side of the method registry (the list is method_list.h): what
// an actor builds for each method, torch-free, from the method folder's
// NAME_entry.cpp; learner_registry.h has the learner's side and
// method_configs.h the config checks. The bonus models stay in namespace
// irvic::bonus, wherever their folder.
#include <cstdint>
#include <memory>
#include <vector>

#include "common/bonus/frozen_model.h"
#include "common/bonus/state_bonus.h"
#include "common/env/encoding.h"
#include "common/methods/method.h"
#include "common/methods/method_configs.h"
#include "common/methods/method_list.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

// The actor's side of a method: no torch, so actor processes run without it.
struct MethodEntry {
  proto::MethodConfig::MethodCase method;
  const char* label;  // in messages: "goal", "option-discovery", "InfoBot"
  std::unique_ptr<ActorPolicy> (*make_actor_policy)(const proto::RunConfig& config, int num_envs, uint64_t seed,
                                                    const bonus::FrozenModel* frozen);
  // For a method whose artifact serves a transfer bonus (nullptr otherwise;
  // bonus_source_method names only methods that have one): b(s) of the bonus
  // `config` from the frozen model the learner made of that artifact
  // (LearnerEntry::frozen_state); the model's constructor refuses a model of
  // another method or view.
  std::unique_ptr<bonus::StateBonusModel> (*make_state_bonus)(const proto::BonusConfig& config,
                                                              const bonus::FrozenModel& frozen,
                                                              const env::ObservationLayout& layout);
};

#define IRVIC_DECLARE_ENTRY(method_case, name) const MethodEntry& name##_entry();
IRVIC_METHODS(IRVIC_DECLARE_ENTRY)
#undef IRVIC_DECLARE_ENTRY

// The entry of `method`; throws std::invalid_argument for METHOD_NOT_SET.
const MethodEntry& method_entry(proto::MethodConfig::MethodCase method);

// b(s) of config.kind() from the frozen model the learner served; nullptr for
// the kinds without one.
std::unique_ptr<bonus::StateBonusModel> make_state_bonus_model(const proto::BonusConfig& config,
                                                               const bonus::FrozenModel* frozen,
                                                               const env::ObservationLayout& layout);

}  // namespace irvic::methods
