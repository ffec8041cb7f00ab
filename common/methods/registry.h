#pragma once
// The method registry: the only list of the methods. Each folder under
// common/methods/ (goal/, options/, infobot/) defines its entry in
// <folder>/<name>_entry.cpp; its torch-free config validation is beside it
// (<folder>/<name>_config.cpp, declared in method_configs.h and dispatched by
// validate_method_config). Adding a method: a oneof case in
// proto/irvic/config.proto, a folder with its networks, actor policy, learner,
// validation and entry, the entry's declaration here and a case in
// method_entry (ARCHITECTURE.md section 4, "A method"). The bonus models stay
// in namespace irvic::bonus, wherever their folder.
#include <cstdint>
#include <memory>
#include <vector>

#include "common/bonus/frozen_model.h"
#include "common/bonus/state_bonus.h"
#include "common/env/encoding.h"
#include "common/methods/method.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

struct MethodEntry {
  proto::MethodConfig::MethodCase method;
  const char* label;  // in messages: "goal", "option-discovery", "InfoBot"
  std::unique_ptr<ActorPolicy> (*make_actor_policy)(const proto::RunConfig& config, int num_envs, uint64_t seed,
                                                    const bonus::FrozenModel* frozen);
  std::unique_ptr<LearnerMethod> (*make_learner)(const proto::RunConfig& config, LearnerGroup* group);
  // For a method whose artifact serves a transfer bonus (both nullptr
  // otherwise; bonus_source_method names only methods that have them):
  // what the frozen model carries beside the artifact checkpoint's parameters
  // (e.g. the option count K), from that checkpoint's method state...
  std::vector<NamedArray> (*frozen_state)(const proto::RunConfig& source, const MethodState& state);
  // ...and b(s) of the bonus `config` from such a frozen model; the model's
  // constructor refuses a model of another method or view.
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
