#pragma once
// A diagonal Gaussian as the encoders output it: the option encoder's
// p(z | omega, x_1..t) and InfoBot's p(z | h_t, goal).
#include <torch/torch.h>

namespace irvic::models {

struct Gaussian {
  torch::Tensor mu;
  torch::Tensor sigma;
};

}  // namespace irvic::models
