#pragma once
// The actor's half of option discovery (option_nets.h's OptionAgent) without
// LibTorch: the encoder p(z | omega, x_1..t) (trunk + direction + one-hot
// omega -> GRU -> tanh layer -> mu, softplus std) and the reactive policy
// pi(a | x_t, z_t), in Eigen, from the parameters the learner broadcasts.
// The policy's critic is the learner's alone; its parameters are skipped.
#include <cstdint>
#include <string>

#include "common/env/encoding.h"
#include "common/inference/conv_trunk.h"
#include "common/inference/layers.h"

namespace irvic::inference {

class OptionAgentForward {
 public:
  OptionAgentForward(const env::ObservationLayout& layout, int hidden, int z_dim, int max_options);
  // OptionAgent's FlatParameters signature (the critic included).
  std::string signature() const;
  // flat: OptionAgent's FlatParameters values (n floats, checked).
  void load(const float* flat, int64_t n);
  // obs [N, layout.size]; options [N, max_options] one-hot; h [N, hidden],
  // advanced one step in place; noise [N, z_dim] (z = mu + sigma * noise);
  // log_probs <- [N, kNumActions].
  void step(const float* obs, int64_t n, const Matrix& options, Matrix& h, const float* noise, Matrix& log_probs);
  // What the frozen-model bonuses score a single observation by: the
  // encoder's first step from a zero state for every option omega < k; row
  // i * k + omega of mu and sigma [N * k, z_dim] is observation i, option omega.
  void first_step_codes(const float* obs, int64_t n, int k, Matrix& mu, Matrix& sigma);
  // log pi [N * k, kNumActions] of observation i with z's row i * k + omega.
  void policy_log_probs(const float* obs, int64_t n, int k, const Matrix& z, Matrix& log_probs);
  int hidden() const { return hidden_; }
  int z_dim() const { return z_dim_; }
  int max_options() const { return max_options_; }

 private:
  void head(const Matrix& h, Matrix& mu, Matrix& sigma);  // tanh layer -> mu, softplus std
  void policy(Matrix& log_probs);                         // actor on policy_in_
  // out [N * k, width]: row i * k + omega starts with trunk_out_'s row i and
  // observation i's direction, zeros after.
  void tile_features(const float* obs, int64_t n, int k, int64_t width, Matrix& out) const;

  env::ObservationLayout layout_;
  int hidden_, z_dim_, max_options_;
  ConvTrunk encoder_trunk_, policy_trunk_;
  GruCell gru_;
  Linear head_hidden_, mu_, std_;
  Linear actor_hidden_, actor_out_;
  Matrix trunk_out_, gru_in_, first_state_, u_, mu_out_, std_out_, policy_in_, actor_hidden_out_;
};

}  // namespace irvic::inference
