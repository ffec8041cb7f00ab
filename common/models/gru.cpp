#include "common/models/gru.h"

#include <cmath>

#include "common/models/gru_sequence.h"

namespace irvic::models {

GruImpl::GruImpl(int input_size, int hidden_size, GruInit init) : hidden_(hidden_size) {
  torch::Tensor w_ih = torch::empty({3 * hidden_size, input_size});
  torch::Tensor w_hh = torch::empty({3 * hidden_size, hidden_size});
  torch::Tensor b_ih = torch::empty({3 * hidden_size});
  torch::Tensor b_hh = torch::empty({3 * hidden_size});
  if (init == GruInit::Orthogonal) {
    torch::nn::init::orthogonal_(w_ih);
    torch::nn::init::orthogonal_(w_hh);
    b_ih.zero_();
    b_hh.zero_();
  } else {
    const double bound = 1.0 / std::sqrt(static_cast<double>(hidden_size));
    w_ih.uniform_(-bound, bound);
    w_hh.uniform_(-bound, bound);
    b_ih.uniform_(-bound, bound);
    b_hh.uniform_(-bound, bound);
  }
  w_ih_ = register_parameter("weight_ih", w_ih);
  w_hh_ = register_parameter("weight_hh", w_hh);
  b_ih_ = register_parameter("bias_ih", b_ih);
  b_hh_ = register_parameter("bias_hh", b_hh);
}

torch::Tensor GruImpl::cell(const torch::Tensor& input_gates, const torch::Tensor& h) {
  const auto hidden_gates = torch::nn::functional::linear(h, w_hh_, b_hh_);
  const auto gi = input_gates.chunk(3, 1);
  const auto gh = hidden_gates.chunk(3, 1);
  const auto r = torch::sigmoid(gi[0] + gh[0]);
  const auto z = torch::sigmoid(gi[1] + gh[1]);
  const auto n = torch::tanh(gi[2] + r * gh[2]);
  return n + z * (h - n);  // (1 - z) * n + z * h
}

torch::Tensor GruImpl::step(const torch::Tensor& x, const torch::Tensor& h) {
  return cell(torch::nn::functional::linear(x, w_ih_, b_ih_), h);
}

torch::Tensor GruImpl::sequence(const torch::Tensor& x, const torch::Tensor& h0, const torch::Tensor& keep) {
  return gru_sequence(x, h0, keep, w_ih_, w_hh_, b_ih_, b_hh_);
}

}  // namespace irvic::models
