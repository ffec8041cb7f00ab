#pragma once
// The GRU unrolled over a rollout as one autograd node. Autograd over the
// cell's dozen tensor ops recorded ~100 nodes per update of the goal policy
// and ran the recurrent weight's gradient as one small GEMM per step; here the
// gates are computed in one pass per step, and the backward pass takes the
// weight gradients as one GEMM each over all steps. Mostly-zero inputs (a
// one-hot view) skip the GEMMs of the input weights for sums over the nonzeros.
#include <torch/torch.h>

namespace irvic::models {

// PyTorch's GRU equations and parameter layout (r, z, n). x [T, B, In],
// h0 [B, H], keep [T, B, 1] multiplies the state before each step (0 where an
// episode starts); w_ih [3H, In], w_hh [3H, H], b_ih, b_hh [3H]. Returns every
// step's state, [T, B, H]. Gradients flow to x, h0 and the four parameters.
torch::Tensor gru_sequence(const torch::Tensor& x, const torch::Tensor& h0, const torch::Tensor& keep,
                           const torch::Tensor& w_ih, const torch::Tensor& w_hh, const torch::Tensor& b_ih,
                           const torch::Tensor& b_hh);

}  // namespace irvic::models
