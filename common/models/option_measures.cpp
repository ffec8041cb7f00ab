#include "common/models/option_measures.h"

#include <cmath>

namespace irvic::models {

torch::Tensor kl_to_standard_normal(const Gaussian& g) {
  const auto var = g.sigma.pow(2);
  return 0.5 * (g.mu.pow(2) + var - 1.0 - var.log()).sum(-1);
}

torch::Tensor kl_to_option_mixture(const torch::Tensor& log_pi) {
  const int64_t options = log_pi.size(-2);
  const auto log_mixture = torch::logsumexp(log_pi, -2, true) - std::log(static_cast<double>(options));
  return (log_pi.exp() * (log_pi - log_mixture)).sum(-1);
}

}  // namespace irvic::models
