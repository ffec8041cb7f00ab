#pragma once
// Weight initialization of the reference networks: orthogonal convolutions,
// Linear layers with unit-norm rows (torch-ac style), zero biases.
#include <torch/torch.h>

namespace irvic::models {

void init_conv_orthogonal(torch::nn::Conv2d& conv, double gain = 1.0);
// Rows of N(0, 1) scaled to norm `scale` (1 by default; policy heads use a small one).
void init_linear_normalized_rows(torch::nn::Linear& linear, double scale = 1.0);

}  // namespace irvic::models
