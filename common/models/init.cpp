#include "common/models/init.h"

namespace irvic::models {

void init_conv_orthogonal(torch::nn::Conv2d& conv, double gain) {
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(conv->weight, gain);
  if (conv->bias.defined()) conv->bias.zero_();
}

void init_linear_normalized_rows(torch::nn::Linear& linear, double scale) {
  torch::NoGradGuard no_grad;
  linear->weight.normal_(0.0, 1.0);
  linear->weight.mul_(scale / linear->weight.pow(2).sum(1, true).sqrt());
  if (linear->bias.defined()) linear->bias.zero_();
}

}  // namespace irvic::models
