#pragma once
// A GRU cell with PyTorch's gate equations and parameter layout (r, z, n),
// and unrolled over a rollout as one autograd node (gru_sequence.h).
#include <torch/torch.h>

#include "common/models/gru_init.h"

namespace irvic::models {

class GruImpl : public torch::nn::Module {
 public:
  GruImpl(int input_size, int hidden_size, GruInit init = GruInit::Uniform);

  // One step: x [B, In], h [B, H] -> h' [B, H].
  torch::Tensor step(const torch::Tensor& x, const torch::Tensor& h);
  // x [T, B, In], h0 [B, H], keep [T, B, 1] multiplies the state before each
  // step (0 where an episode starts). Returns every step's state, [T, B, H].
  torch::Tensor sequence(const torch::Tensor& x, const torch::Tensor& h0, const torch::Tensor& keep);

  int hidden_size() const { return hidden_; }

 private:
  torch::Tensor cell(const torch::Tensor& input_gates, const torch::Tensor& h);

  int hidden_;
  torch::Tensor w_ih_, w_hh_, b_ih_, b_hh_;
};
TORCH_MODULE(Gru);

}  // namespace irvic::models
