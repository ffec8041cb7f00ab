#pragma once
// The actor's half of InfoBot (infobot_net.h) without LibTorch: trunk +
// direction -> GRU -> z-encoder p(z | h_t, goal) (tanh layer -> mu, softplus
// std) -> actor on [h_t, z_t], in Eigen, from the parameters the learner
// broadcasts. The critic is the learner's alone; its parameters are skipped.
#include <cstdint>
#include <string>

#include "common/env/encoding.h"
#include "common/inference/conv_trunk.h"
#include "common/inference/layers.h"

namespace irvic::inference {

class InfoBotForward {
 public:
  InfoBotForward(const env::ObservationLayout& layout, int hidden, int z_dim);
  // InfoBotNet's FlatParameters signature (the critic included).
  std::string signature() const;
  // flat: InfoBotNet's FlatParameters values (n floats, checked).
  void load(const float* flat, int64_t n);
  // obs [N, layout.size]; h [N, hidden], advanced one step in place; noise
  // [N, z_dim] (z = mu + sigma * noise); log_probs <- [N, kNumActions].
  void step(const float* obs, int64_t n, Matrix& h, const float* noise, Matrix& log_probs);
  // The recurrent half of step(): h [N, hidden] advanced by obs in place.
  void advance(const float* obs, int64_t n, Matrix& h);
  // advance() in two halves: the GRU's input gates gi [N, 3 hidden], a
  // function of the view and the direction alone, then the step from them.
  void input_gates(const float* obs, int64_t n, Matrix& gi);
  void advance_from_gates(const Matrix& gi, Matrix& h) { gru_.step_from_input_gates(gi, h); }
  // p(z | h, goal of obs): mu, sigma [N, z_dim].
  void code(const float* obs, int64_t n, const Matrix& h, Matrix& mu, Matrix& sigma);
  int hidden() const { return hidden_; }
  int z_dim() const { return z_dim_; }

 private:
  env::ObservationLayout layout_;
  int hidden_, z_dim_;
  ConvTrunk trunk_;
  GruCell gru_;
  Linear z_hidden_, mu_, std_, actor_hidden_, actor_out_;
  Matrix trunk_out_, gru_in_, gates_, z_in_, u_, mu_out_, std_out_, actor_in_, actor_hidden_out_;
};

}  // namespace irvic::inference
