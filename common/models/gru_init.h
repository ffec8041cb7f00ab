#pragma once
// How a GRU's parameters start (torch-free, so configs can name it anywhere).
namespace irvic::models {

enum class GruInit {
  Uniform,     // PyTorch's default: weights and biases uniform in +-1/sqrt(hidden)
  Orthogonal,  // weight_ih and weight_hh each orthogonal as one matrix, biases zero
};

}  // namespace irvic::models
