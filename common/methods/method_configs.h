#pragma once
// Each method's torch-free config entry (config::validate reads it; the
// checks live in the method's folder: goal/goal_config.cpp, ...).
#include <vector>

#include "common/methods/method_list.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

struct MethodConfigEntry {
  // Throws config::ConfigError naming the first invalid field of the method
  // (and the env and A2C settings it needs).
  void (*validate)(const proto::RunConfig& config);
  // Trains on a goal task: held-out evaluation and data-parallel learners apply.
  bool goal_driven;
  // The transfer bonus kinds whose frozen model is this method's artifact.
  std::vector<proto::BonusConfig::Kind> bonus_kinds;
};

#define IRVIC_DECLARE_CONFIG_ENTRY(method_case, name) const MethodConfigEntry& name##_config_entry();
IRVIC_METHODS(IRVIC_DECLARE_CONFIG_ENTRY)
#undef IRVIC_DECLARE_CONFIG_ENTRY

// The entry of `method`; throws config::ConfigError for METHOD_NOT_SET.
const MethodConfigEntry& method_config_entry(proto::MethodConfig::MethodCase method);
void validate_method_config(const proto::RunConfig& config);
bool goal_driven(const proto::RunConfig& config);

// The method whose pretrained model a bonus kind reads (IRVIC, DIAYN and
// RANDOM_NETWORK: options; INFOBOT: infobot); METHOD_NOT_SET for the kinds
// without a model (NONE, COUNT, HEURISTIC).
proto::MethodConfig::MethodCase bonus_source_method(proto::BonusConfig::Kind kind);

}  // namespace irvic::methods
