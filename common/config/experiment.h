#pragma once
// Experiment manifests (proto/irvic/experiment.proto, configs/experiments/):
// parsing, the checks that keep one sound, and the pretraining run behind a
// name (beta-sweep names included).
#include <optional>
#include <string>
#include <vector>

#include "irvic/experiment.pb.h"

namespace irvic::config {

// Parses the text-format manifest at `path`, on its `base` (a path relative
// to it) when it names one; throws ConfigError (file:line:
// column) when it does not parse.
proto::Experiment load_experiment(const std::string& path);

// Every problem of a parsed manifest, one sentence each (empty: sound).
// Paths in it are relative to `repo_root`; every config is loaded with its
// overrides and validated.
std::vector<std::string> experiment_problems(const proto::Experiment& experiment, const std::string& repo_root);

// The pretraining run called `name`: a listed one, or a beta-sweep encoder
// (beta_sweep.name_prefix followed by a number). nullopt when there is none.
std::optional<proto::Pretraining> find_pretraining(const proto::Experiment& experiment, const std::string& name);

// The listed pretraining run that trains exactly what `run` trains (its
// config with its overrides applied, field for field), when `run` is not
// itself listed: a beta-sweep point at the beta of a listed run (the sweep's
// beta 1e-2 is Table 1's N6S25 encoder) is then that run, not a second
// training of it. nullopt when none is. Configs are read relative to
// `repo_root`; throws ConfigError when one cannot be.
std::optional<proto::Pretraining> listed_run_training_the_same(const proto::Experiment& experiment,
                                                                const proto::Pretraining& run,
                                                                const std::string& repo_root);

}  // namespace irvic::config
