#pragma once
// Unsupervised option discovery with A2C (shared/design/algorithm.md
// section 3): IR-VIC (beta > 0), VIC (beta = 0) and DIAYN. A rollout is one
// option episode of exactly H steps per env.
#include <torch/torch.h>

#include <deque>

#include "common/env/random.h"
#include "common/methods/method.h"
#include "common/methods/options/option_agent_forward.h"
#include "common/methods/options/option_nets.h"
#include "common/methods/options/option_schedules.h"
#include "common/models/flat_parameters.h"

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
  std::string signature_;
  // The forward in Eigen (the LibTorch module's within 1e-5, pinned by
  // option_agent_forward_test).
  inference::OptionAgentForward forward_;
  int num_options_;
  bool noise_ = false;
  inference::Matrix state_;    // encoder GRU state [M, hidden]
  inference::Matrix one_hot_;  // [M, max_options]
  inference::Matrix log_probs_;  // [M, kNumActions] of the last step
  env::Rng rng_;
};

class OptionLearner final : public LearnerMethod {
 public:
  explicit OptionLearner(const proto::RunConfig& config);
  std::vector<rollout::FieldSpec> extra_fields() const override { return option_fields(config_); }
  std::string model_signature() const override;
  const float* parameters() const override { return params_.data(); }
  int64_t parameter_count() const override { return params_.size(); }
  std::vector<NamedArray> actor_state() const override;
  Metrics update(const Batch& batch) override;
  MethodState checkpoint_state() const override;
  void restore(const std::vector<float>& parameters, const MethodState& state) override;
  std::string headline_metric() const override { return "empowerment"; }
  bool checkpoint_requested() override;
  bool artifact_improved(std::string* description) override;

  int num_options() const { return curriculum_.num_options(); }

 private:
  void record_decoding(const torch::Tensor& options, const torch::Tensor& decoded);
  int options_reached() const;

  proto::OptionConfig config_;
  proto::A2CConfig a2c_;
  env::ObservationLayout layout_;
  bool diayn_;
  float position_scale_;  // multiplies positions on their way into q
  int seeded_;
  models::OptionAgent agent_;
  models::FlatParameters params_;
  models::FlatRmsProp optimizer_;
  models::OptionInference inference_;
  models::FlatParameters inference_params_;
  models::FlatAdam inference_optimizer_;
  OptionCurriculum curriculum_;
  BetaSchedule beta_;
  uint64_t updates_ = 0;
  uint64_t episodes_ = 0;
  std::vector<std::deque<uint8_t>> decoded_right_;  // per option, the latest outcomes
  std::deque<double> recent_empowerment_;
  bool checkpoint_requested_ = false;
  double best_reached_ = -1.0;
  double best_empowerment_ = -1e30;
};

}  // namespace irvic::methods
