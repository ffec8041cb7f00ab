#pragma once
// The method registry: the only list of the methods. Each folder under
// common/methods/ (goal/, options/, infobot/) defines two entries: what an
// actor builds, torch-free, in <folder>/<name>_entry.cpp (here), and what a
// learner builds, in <folder>/<name>_learner_entry.cpp (learner_registry.h).
// Its torch-free config validation is beside them (<folder>/<name>_config.cpp,
// declared in method_configs.h and dispatched by validate_method_config).
// Adding a method: a oneof case in proto/irvic/config.proto, a folder with its
// networks, actor policy, learner, validation and entries, the entries'
// declarations and a case in method_entry and learner_entry (docs/adding_things.md,
// "A method"). The bonus models stay in namespace irvic::bonus,
// wherever their folder.
#include <cstdint>
#include <memory>
#include <vector>

#include "common/bonus/frozen_model.h"
#include "common/bonus/state_bonus.h"
#include "common/env/encoding.h"
#include "common/methods/method.h"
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

const MethodEntry& goal_entry();
const MethodEntry& options_entry();
const MethodEntry& infobot_entry();

// The entry of `method`; throws std::invalid_argument for METHOD_NOT_SET.
const MethodEntry& method_entry(proto::MethodConfig::MethodCase method);

// The method whose pretrained model a bonus kind reads (IRVIC, DIAYN and
// RANDOM_NETWORK: options; INFOBOT: infobot); METHOD_NOT_SET for the kinds
// without a model (NONE, COUNT, HEURISTIC).
proto::MethodConfig::MethodCase bonus_source_method(proto::BonusConfig::Kind kind);

// b(s) of config.kind() from the frozen model the learner served; nullptr for
// the kinds without one.
std::unique_ptr<bonus::StateBonusModel> make_state_bonus_model(const proto::BonusConfig& config,
                                                               const bonus::FrozenModel* frozen,
                                                               const env::ObservationLayout& layout);

}  // namespace irvic::methods
