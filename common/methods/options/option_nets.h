#pragma once
// The networks of option discovery (shared/design/algorithm.md section 2):
//   OptionEncoder   p_phi(z_t | omega, x_1..t): trunk + direction + one-hot
//                   omega -> GRU -> Linear + tanh -> Gaussian (mu, softplus std)
//   ReactivePolicy  pi_theta(a_t | x_t, z_t): its own trunk + direction + z,
//                   never the option or the history; a critic on the same
//                   input, detached
//   OptionInference q_nu(omega | s0, sf) (or DIAYN's q(omega | s_t)) from (x, y)
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/models/conv_trunk.h"
#include "common/models/gaussian.h"
#include "common/models/gru.h"

namespace irvic::models {

class OptionEncoderImpl : public torch::nn::Module {
 public:
  OptionEncoderImpl(const env::ObservationLayout& layout, int hidden, int z_dim, int max_options,
                    GruInit gru_init = GruInit::Uniform);
  // obs [N, obs size], option one-hot [N, max_options] -> GRU input
  torch::Tensor inputs(const torch::Tensor& obs, const torch::Tensor& option_one_hot);
  Gaussian head(const torch::Tensor& state);
  Gru& gru() { return gru_; }
  int hidden() const { return hidden_; }

 private:
  env::ObservationLayout layout_;
  int hidden_;
  ConvTrunk trunk_{nullptr};
  Gru gru_{nullptr};
  torch::nn::Linear hidden_layer_{nullptr}, mu_{nullptr}, std_{nullptr};
};
TORCH_MODULE(OptionEncoder);

class ReactivePolicyImpl : public torch::nn::Module {
 public:
  ReactivePolicyImpl(const env::ObservationLayout& layout, int hidden, int z_dim, double init_scale = 0.01);
  // trunk(x) + direction: [N, hidden + 4]
  torch::Tensor features(const torch::Tensor& obs);
  torch::Tensor logits(const torch::Tensor& features, const torch::Tensor& z);
  // The critic does not train the trunk or the encoder.
  torch::Tensor value(const torch::Tensor& features, const torch::Tensor& z);

 private:
  env::ObservationLayout layout_;
  ConvTrunk trunk_{nullptr};
  torch::nn::Linear actor_hidden_{nullptr}, actor_out_{nullptr}, critic_hidden_{nullptr}, critic_out_{nullptr};
};
TORCH_MODULE(ReactivePolicy);

// What actors run: encoder + policy, broadcast as one parameter buffer.
class OptionAgentImpl : public torch::nn::Module {
 public:
  OptionAgentImpl(const env::ObservationLayout& layout, int hidden, int z_dim, int max_options,
                  double policy_init_scale = 0.01, GruInit gru_init = GruInit::Uniform);
  OptionEncoder encoder{nullptr};
  ReactivePolicy policy{nullptr};
};
TORCH_MODULE(OptionAgent);

class OptionInferenceImpl : public torch::nn::Module {
 public:
  // `positions`: 2 for q(omega | s0, sf), 1 for DIAYN's q(omega | s_t).
  OptionInferenceImpl(int positions, int hidden, int max_options);
  // Each of `xy` is [N, 2] raw cell coordinates; returns logits [N, max_options].
  torch::Tensor logits(const std::vector<torch::Tensor>& xy);

 private:
  torch::nn::Linear embed_{nullptr}, hidden1_{nullptr}, hidden2_{nullptr}, out_{nullptr};
};
TORCH_MODULE(OptionInference);

// Slices `a` and `b` of `t` along `dim` trade places (an option moving to another slot).
void swap_option_slices(const torch::Tensor& t, int64_t dim, int64_t a, int64_t b);

// log_softmax over the first `k` slots; the rest get -inf.
torch::Tensor masked_log_softmax(const torch::Tensor& logits, int k);

}  // namespace irvic::models
