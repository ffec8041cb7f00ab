#include "common/inference/action_sampling.h"

#include <cmath>

namespace irvic::inference {

int sample_categorical(const float* log_probs, int n, double u) {
  double cumulative = 0.0;
  for (int i = 0; i < n; ++i) {
    cumulative += std::exp(static_cast<double>(log_probs[i]));
    if (u < cumulative) return i;
  }
  // u fell in the rounding gap at the top: the last action with mass.
  for (int i = n - 1; i > 0; --i) {
    if (std::exp(log_probs[i]) > 0.0) return i;
  }
  return 0;
}

void sample_actions(const float* log_probs, int64_t rows, int n, env::Rng& rng, int32_t* actions,
                    float* behaviour_logp) {
  for (int64_t i = 0; i < rows; ++i) {
    const float* row = log_probs + i * n;
    const int a = sample_categorical(row, n, rng.uniform01());
    actions[i] = a;
    behaviour_logp[i] = row[a];
  }
}

}  // namespace irvic::inference
