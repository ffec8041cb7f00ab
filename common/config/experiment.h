#pragma once
// Experiment manifests (proto/irvic/experiment.proto, configs/experiments/):
// parsing, the checks that keep one sound, and the pretraining run behind a
// name (beta-sweep names included).
#include <optional>
#include <string>
#include <vector>

#include "irvic/experiment.pb.h"

namespace irvic::config {

// Parses the text-format manifest at `path`; throws ConfigError (file:line:
// column) when it does not parse.
proto::Experiment load_experiment(const std::string& path);

// Every problem of a parsed manifest, one sentence each (empty: sound).
// Paths in it are relative to `repo_root`; every config is loaded with its
// overrides and validated.
std::vector<std::string> experiment_problems(const proto::Experiment& experiment, const std::string& repo_root);

// The pretraining run called `name`: a listed one, or a beta-sweep encoder
// (beta_sweep.name_prefix followed by a number). nullopt when there is none.
std::optional<proto::Pretraining> find_pretraining(const proto::Experiment& experiment, const std::string& name);

}  // namespace irvic::config
