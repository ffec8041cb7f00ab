#pragma once
// The actor's half of InfoBot: the Eigen forward (torch-free), its noise and
// action sampling.
#include <string>
#include <vector>

#include "common/env/random.h"
#include "common/methods/infobot/infobot_forward.h"
#include "common/methods/method.h"

namespace irvic::methods {

namespace infobot_field {
constexpr const char* kInitialState = "h0";  // f32 [M][hidden]: GRU state before step 0
constexpr const char* kNoise = "eps";        // f32 [T][M][z]: reparameterization noise of z_t
}  // namespace infobot_field

// InfoBot's rollout fields beyond rollout::common_fields().
std::vector<rollout::FieldSpec> infobot_fields(const proto::InfoBotConfig& config);

class InfoBotActorPolicy final : public ActorPolicy {
 public:
  InfoBotActorPolicy(const proto::RunConfig& config, int num_envs, uint64_t seed);
  std::vector<rollout::FieldSpec> extra_fields() const override;
  std::string model_signature() const override;
  void set_parameters(const ParameterView& params) override;
  void begin_rollout(const env::VectorEnv& envs, rollout::Rollout& rollout) override;
  void act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) override;
  void after_step(const env::VectorEnv& envs, int t, rollout::Rollout& rollout) override;

 private:
  env::ObservationLayout layout_;
  int num_envs_;
  // The forward in Eigen (the LibTorch module's within 1e-5, pinned by
  // infobot_forward_test).
  inference::InfoBotForward forward_;
  std::string signature_;  // model_signature(), written once (the actor checks every version against it)
  inference::Matrix state_;      // [M, hidden]
  inference::Matrix log_probs_;  // [M, kNumActions] of the last step
  env::Rng rng_;
};

}  // namespace irvic::methods
