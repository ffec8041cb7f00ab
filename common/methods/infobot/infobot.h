#pragma once
// InfoBot trained with A2C on goal-driven episodes (the supervised baseline of
// the paper's Table 1): recurrent, goal through the bottleneck z only,
// r_t = reward_scale * R_e - beta * KL_t - alpha * log pi, beta * KL_t also in
// the loss, beta on a schedule of env steps. Its artifact is the frozen
// encoder of the INFOBOT transfer bonus. The learner's half; the actor's is
// infobot_actor_policy.h.
#include <torch/torch.h>

#include "common/methods/infobot/infobot_actor_policy.h"
#include "common/methods/infobot/infobot_net.h"
#include "common/methods/method.h"
#include "common/models/flat_parameters.h"

namespace irvic::methods {


// beta's weight after `env_steps` steps: 0 for the delay, then a linear ramp to 1.
double infobot_beta_weight(const proto::InfoBotConfig& config, uint64_t env_steps);

class InfoBotLearner final : public LearnerMethod {
 public:
  // `group`: the other data-parallel learners (nullptr: this one alone).
  explicit InfoBotLearner(const proto::RunConfig& config, LearnerGroup* group = nullptr);
  std::vector<rollout::FieldSpec> extra_fields() const override;
  std::string model_signature() const override;
  const float* parameters() const override { return params_.data(); }
  int64_t parameter_count() const override { return params_.size(); }
  std::vector<NamedArray> actor_state() const override { return {}; }
  Metrics update(const Batch& batch) override;
  MethodState checkpoint_state() const override;
  void restore(const std::vector<float>& parameters, const MethodState& state) override;
  std::string headline_metric() const override { return "success_rate"; }
  // Once beta is at full weight: the latest parameters, every 50 updates.
  bool artifact_improved(std::string* description) override;

 private:
  int seeded_;  // first member: seeds torch before the network is built
  LearnerGroup* group_;
  proto::A2CConfig a2c_;
  proto::InfoBotConfig config_;
  env::ObservationLayout layout_;
  models::InfoBotNet net_;
  models::FlatParameters params_;
  models::FlatRmsProp optimizer_;
  uint64_t env_steps_ = 0;  // by every rank
  uint64_t updates_ = 0;
  double last_kl_ = 0.0;
};

}  // namespace irvic::methods
