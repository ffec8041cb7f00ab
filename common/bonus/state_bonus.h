#pragma once
// b(s) of the exploration bonus from a frozen model, on a batch of
// observations. Torch stays behind this interface: the models are in their
// method's folder (common/methods/options/, common/methods/infobot/), made by
// methods::make_state_bonus_model (common/methods/registry.h).
#include <cstdint>
#include <memory>

#include "common/bonus/frozen_model.h"
#include "common/env/encoding.h"

namespace irvic::bonus {

// How often a memoized model served b from its cache (the runtime benchmark's hit rate).
struct BonusCacheCounts {
  int64_t lookups = 0;
  int64_t hits = 0;
};

class StateBonusModel {
 public:
  virtual ~StateBonusModel() = default;
  virtual BonusCacheCounts cache_counts() const { return {}; }
  // obs [n][layout size]: one observation per env, in env order -> out [n]
  // (a recurrent model advances each env's state by it).
  virtual void compute(const float* obs, int n, float* out) = 0;
  // obs [k][layout size]: the final observations of the episodes of envs
  // env_index[0..k) -> out [k]; no state is carried past them (those
  // episodes end). Stateless models score them as compute() does.
  virtual void score_final(const float* obs, const int* env_index, int k, float* out) {
    (void)env_index;
    compute(obs, k, out);
  }
  // Envs with starting[i] begin an episode at obs[i] (a recurrent model
  // resets its state there).
  virtual void start_episodes(const float* obs, const uint8_t* starting, int n) {
    (void)obs;
    (void)starting;
    (void)n;
  }
  // Envs with starting[i] begin an episode whose first observation the next
  // compute() brings (a recurrent model zeroes its state).
  virtual void reset_episodes(const uint8_t* starting, int n) {
    (void)starting;
    (void)n;
  }
};

}  // namespace irvic::bonus
