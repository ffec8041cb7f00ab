#pragma once
// Run configs: protobuf text-format files following proto/irvic/config.proto,
// `--set path=value` overrides, validation that names the offending field, and
// the conversions to the env core's types.
#include <string>
#include <utility>
#include <vector>

#include "common/config/config_error.h"
#include "common/env/env_spec.h"
#include "common/env/layout_sets.h"
#include "irvic/config.pb.h"

namespace irvic::config {

// The most envs one actor may run: the learner refuses bigger hellos.
inline constexpr int kMaxEnvsPerActor = 4096;
// The most learners one data-parallel run may have.
inline constexpr int kMaxLearners = 256;

using proto::RunConfig;

// `source` names the text in errors ("configs/x.pbtxt:3:7: ...").
RunConfig parse_run_config(const std::string& text, const std::string& source);
RunConfig load_run_config(const std::string& path);

// Applies "a2c.lr=1e-3" (any scalar field, by its dotted path). Unknown
// fields and values that do not parse are errors naming the field.
void apply_override(RunConfig& config, const std::string& assignment);
void apply_overrides(RunConfig& config, const std::vector<std::string>& assignments);

// Throws ConfigError naming the first field with an invalid value.
void validate(const RunConfig& config);

// runtime.data_parallel.store_address as (host, port); throws ConfigError
// naming the field when it is not host:port.
std::pair<std::string, int> store_host_port(const std::string& address);

// Text format with every field spelled out, defaults included.
std::string to_text(const RunConfig& config);
void save_run_config(const RunConfig& config, const std::string& path);

env::EnvSpec env_spec(const RunConfig& config);
// How training episodes pick layouts; `split` picks an evaluation split.
env::LayoutChoice layout_choice(const RunConfig& config);
env::LayoutChoice evaluation_layout_choice(const RunConfig& config, env::LayoutSplit split);

}  // namespace irvic::config
