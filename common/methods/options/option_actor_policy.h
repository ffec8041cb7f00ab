#pragma once
// The actor's half of option discovery: an option per env and option episode,
// the Eigen forward (torch-free), z's noise and action sampling.
#include <string>
#include <vector>

#include "common/env/random.h"
#include "common/methods/method.h"
#include "common/methods/options/option_agent_forward.h"

namespace irvic::methods {

namespace option_field {
constexpr const char* kOption = "option";            // i32 [M]: omega, sampled at the episode start
constexpr const char* kNumOptions = "num_options";   // i32 [M]: K it was sampled from
constexpr const char* kNoise = "eps";                // f32 [T][M][z]: reparameterization noise (0: z = mu)
}  // namespace option_field

// State the learner sends with the parameters.
constexpr const char* kStateNumOptions = "num_options";
constexpr const char* kStateNoise = "z_noise";

std::vector<rollout::FieldSpec> option_fields(const proto::OptionConfig& config);

class OptionActorPolicy final : public ActorPolicy {
 public:
  OptionActorPolicy(const proto::RunConfig& config, int num_envs, uint64_t seed);
  std::vector<rollout::FieldSpec> extra_fields() const override { return option_fields(config_); }
  std::string model_signature() const override;
  void set_parameters(const ParameterView& params) override;
  void begin_rollout(const env::VectorEnv& envs, rollout::Rollout& rollout) override;
  void act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) override;
  void after_step(const env::VectorEnv&, int, rollout::Rollout&) override {}

 private:
  proto::OptionConfig config_;
  env::ObservationLayout layout_;
  int num_envs_;
  // The forward in Eigen (the LibTorch module's within 1e-5, pinned by
  // option_agent_forward_test).
  inference::OptionAgentForward forward_;
  std::string signature_;  // model_signature(), written once (the actor checks every version against it)
  int num_options_;
  bool noise_ = false;
  inference::Matrix state_;    // encoder GRU state [M, hidden]
  inference::Matrix one_hot_;  // [M, max_options]
  inference::Matrix log_probs_;  // [M, kNumActions] of the last step
  std::vector<int32_t> permutation_;  // stratified_options: the block's draw
  env::Rng rng_;
};

}  // namespace irvic::methods
