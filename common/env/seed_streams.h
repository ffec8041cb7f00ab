#pragma once
// Every random stream of a run, derived from its one seed (config.seed) with
// mix_seed, named here so that no two purposes share a stream by accident.
// Layouts are not among them: a layout is its own seed (layout_sets.h), and a
// VectorEnv derives its envs' and layout picks' streams from its own seed
// (streams 2i + 1 and 2i + 2 for env i).
#include <cstdint>

#include "common/env/random.h"

namespace irvic::env::seed_streams {

// The seed the actors of data-parallel learner `rank` derive their streams
// from (actor ids are per learner): the run's own for rank 0, so a run with
// one learner samples as before.
inline uint64_t learner_rank_actors(uint64_t run_seed, int rank) {
  return rank == 0 ? run_seed : mix_seed(run_seed, 50000 + static_cast<uint64_t>(rank));
}
// An actor's VectorEnv (spawns, layouts, random cut-offs).
inline uint64_t actor_envs(uint64_t run_seed, int actor_id) {
  return mix_seed(run_seed, 1000 + static_cast<uint64_t>(actor_id));
}
// An actor's sampled actions (and options).
inline uint64_t actor_policy(uint64_t run_seed, int actor_id) {
  return mix_seed(run_seed, 2000 + static_cast<uint64_t>(actor_id));
}
// The learner's own generator (kept in its checkpoints).
inline uint64_t learner(uint64_t run_seed) { return mix_seed(run_seed, 7); }
// The random-network bonus's rescale: the envs and the random actions whose states it averages over.
inline uint64_t random_network_rescale_envs(uint64_t run_seed) { return mix_seed(run_seed, 31); }
inline uint64_t random_network_rescale_actions(uint64_t run_seed) { return mix_seed(run_seed, 32); }
// Held-out evaluation: the envs of a fixed split (spawn variants) or of a given layout list.
inline uint64_t evaluation_envs(uint64_t run_seed, int split) {
  return mix_seed(run_seed, 9000 + static_cast<uint64_t>(split));
}
inline uint64_t listed_evaluation_envs(uint64_t run_seed) { return mix_seed(run_seed, 9100); }
// The sampled actions of the validation at env_steps, and of the end-of-run test.
inline uint64_t validation_actions(uint64_t run_seed, uint64_t env_steps) { return mix_seed(run_seed, env_steps); }
inline uint64_t final_test_actions(uint64_t run_seed) { return mix_seed(run_seed, 1u << 30); }

}  // namespace irvic::env::seed_streams
