#pragma once
// The information measures of option discovery, in one place
// (shared/design/algorithm.md sections 3-4). The IR-VIC bottleneck, the
// InfoBot and option-model transfer bonuses and the heatmaps of necessary
// option information all compute theirs here:
//   kl_to_standard_normal  KL(p(z | omega, x_1..t) || N(0, I)): the information
//                          about omega the encoder lets through (IR-VIC, InfoBot)
//   kl_to_option_mixture   KL(pi(. | x, omega) || mean over omega of pi(. | x, omega)):
//                          how much the action depends on the option (DIAYN)
// The empowerment's log q(omega | s_0, s_f) - log p(omega) stays with the
// learner (common/methods/options/option_discovery.cpp), whose prior is per episode.
#include <torch/torch.h>

#include "common/models/gaussian.h"

namespace irvic::models {

// KL(N(mu, sigma^2) || N(0, I)), summed over the last dimension.
torch::Tensor kl_to_standard_normal(const Gaussian& g);

// log_pi [..., K, A] (each option's action log-probabilities in one state) ->
// [..., K]: each option's KL to the mixture of the K options' policies.
torch::Tensor kl_to_option_mixture(const torch::Tensor& log_pi);

}  // namespace irvic::models
