#pragma once
// Drawing actions from a policy's log-probabilities on the actor, torch-free.
#include <cstdint>

#include "common/env/random.h"

namespace irvic::inference {

// Sampling an action from log-probabilities with a uniform u in [0, 1): inverse CDF.
int sample_categorical(const float* log_probs, int n, double u);

// One action per row of log_probs [rows, n] (row-major), one uniform draw of
// `rng` each, in row order; writes the actions and their log-probabilities.
void sample_actions(const float* log_probs, int64_t rows, int n, env::Rng& rng, int32_t* actions,
                    float* behaviour_logp);

}  // namespace irvic::inference
