// A learner's state in and out of checkpoints: the snapshot, the resume, and
// rank 0's state shared with the other data-parallel learners.
#include <spdlog/spdlog.h>

#include <stdexcept>

#include "common/config/run_config.h"
#include "learner/data_parallel/rank_agreement.h"
#include "learner/learner_state.h"

namespace irvic::learner {

wire::CheckpointData Learner::State::checkpoint_data() const {
  const RunCounters& c = progress->counters;
  wire::CheckpointData d;
  d.run_id = run_dir->run_id();
  d.version = c.version;
  d.env_steps = c.env_steps;
  d.updates = c.updates;
  d.episodes = episodes();
  d.dropped_rollouts = actors->dropped_rollouts();
  d.elapsed_s = progress->elapsed_s();
  d.model_signature = method->model_signature();
  d.parameters.assign(method->parameters(), method->parameters() + method->parameter_count());
  d.method_state = method->checkpoint_state();
  if (evaluation) d.best_by_validation = evaluation->checkpoint_state();
  d.config_text = config::to_text(config);
  const auto st = rng.state();
  for (int i = 0; i < 4; ++i) d.rng_state[i] = st.s[i];
  return d;
}

void Learner::State::keep_validated_parameters() {
  const RunDirectory* dir = run_dir.get();
  evaluation->keep_validated([dir, id = dir->run_id(), signature = method->model_signature()](
                                 uint64_t version, uint64_t env_steps, const std::vector<float>& parameters) {
    wire::CheckpointData d;  // parameters only: irvic-evaluate takes the method's state from the run's checkpoint
    d.run_id = id;
    d.version = version;
    d.env_steps = env_steps;
    d.model_signature = signature;
    d.parameters = parameters;
    dir->write_validated(d);
  });
}

// The final checkpoint, and the one after a lost rank; throws on failure.
void Learner::State::final_checkpoint() {
  const RunCounters& c = progress->counters;
  const std::string path = checkpoints->write_now(c.updates);
  spdlog::info("checkpoint v{} at {} env steps: {}", c.version, c.env_steps, path);
}

void Learner::State::restore_counters(const wire::CheckpointData& d) {
  RunCounters& c = counters();
  c.version = d.version;
  c.env_steps = d.env_steps;
  c.updates = d.updates;
  c.elapsed_before_s = d.elapsed_s;
  actors->set_version(c.version);
}

void Learner::State::resume() {
  std::string path;
  const auto d = run_dir->latest_checkpoint(&path);
  if (!d) return;
  if (d->model_signature != method->model_signature()) {
    throw std::runtime_error("checkpoint " + path +
                             " holds a different model than this config builds; use a new run dir");
  }
  method->restore(d->parameters, d->method_state);
  if (evaluation) evaluation->restore(d->best_by_validation, method->parameter_count());
  restore_counters(*d);
  actors->restore_counters(d->episodes, d->dropped_rollouts);
  env::Rng::State st;
  for (int i = 0; i < 4; ++i) st.s[i] = d->rng_state[i];
  rng.set_state(st);
  run_dir->record_resume(d->version, d->env_steps, path);
  run_dir->cut_validated_after(d->version);
  spdlog::info("resumed from {}: version {}, {} env steps", path, d->version, d->env_steps);
}

// Rank 0's state (fresh or resumed) to every other rank, which starts from
// it: the same parameters, optimizer state, counters and clock.
void Learner::State::share_state() {
  std::string bytes;
  if (group->rank() == 0) bytes = wire::encode_checkpoint(checkpoint_data());
  group->broadcast(bytes, 0);
  if (group->rank() == 0) return;
  const wire::CheckpointData d = wire::decode_checkpoint(bytes);
  require_same_run(config, config::parse_run_config(d.config_text, "rank 0's config"), group->rank());
  if (d.model_signature != method->model_signature()) {
    throw std::runtime_error("data-parallel learner " + std::to_string(group->rank()) +
                             ": rank 0 trains a different model than this config builds");
  }
  method->restore(d.parameters, d.method_state);
  restore_counters(d);
  spdlog::info("data-parallel learner {} of {} starts from rank 0's state: version {}, {} env steps", group->rank(),
               group->world_size(), d.version, d.env_steps);
}

}  // namespace irvic::learner
