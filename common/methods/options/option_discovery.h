#pragma once
// Unsupervised option discovery with A2C (shared/design/algorithm.md
// section 3): IR-VIC (beta > 0), VIC (beta = 0) and DIAYN. A rollout is one
// option episode of exactly H steps per env. The learner's half; the actor's
// is option_actor_policy.h.
#include <torch/torch.h>

#include <deque>
#include <future>
#include <memory>

#include "common/methods/method.h"
#include "common/methods/options/decoder_ensemble.h"
#include "common/methods/options/option_actor_policy.h"
#include "common/methods/options/option_confusion.h"
#include "common/methods/options/option_nets.h"
#include "common/methods/options/option_schedules.h"
#include "common/models/flat_parameters.h"

namespace irvic::methods {

// What the decoders give the policy's update (detached), and what their
// backward left for the step.
struct DecoderOutputs {
  torch::Tensor log_q_taken;  // log q of the drawn option: [B], DIAYN [T, B]
  torch::Tensor q_final;      // q over the slots at s_f: [B, max_options]
  torch::Tensor decoded;      // argmax of q at s_f: [B]
  torch::Tensor bonus;        // DISDAIN's disagreement per episode [B]; with the ensemble only
  double disagreement = 0;
};
struct DecoderGradients {
  torch::Tensor loss;  // both decoders' losses, for the finite check
  float inference_norm = 0;
  float ensemble_norm = 0;
  double inference_loss = 0;
  double ensemble_loss = 0;
};

// The parts of one update, defined in option_discovery.cpp: the batch as
// tensors, the encoder and policy's forward, the objective.
struct OptionBatch;
struct PolicyPass;
struct OptionObjective;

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
  int ceiling() const { return curriculum_.ceiling(); }
  uint64_t updates() const { return updates_; }

 private:
  // q's and the ensemble's forward (handed to `outputs` as soon as it is
  // done), then their backward and gradient clipping; on a thread of its own.
  DecoderGradients train_decoders(const torch::Tensor& start, const torch::Tensor& after, const torch::Tensor& options,
                                  int k_sampled, std::promise<DecoderOutputs>& outputs);
  // Rewards (VIC, bottleneck, max-entropy, DISDAIN), advantages and losses.
  OptionObjective compute_objective(const OptionBatch& in, const PolicyPass& pass, const DecoderOutputs& q,
                                    double beta) const;
  // After an applied step: the decoding record, confusion, curriculum and beta
  // schedule move on; the update's metrics.
  Metrics after_step(const OptionBatch& in, const PolicyPass& pass, const DecoderOutputs& q,
                     const OptionObjective& objective, const DecoderGradients& decoder_grads,
                     const std::vector<float>& norms, double beta);
  void record_decoding(const torch::Tensor& options, const torch::Tensor& decoded);
  int options_reached() const;
  // Every curriculum_interval updates: the decoder's confusion since the
  // last report, over the K the batch's episodes were drawn from, into the
  // metrics, and the merged-option rule on it.
  void report_confusion(int k_sampled, Metrics& m);
  // Option `option` trades its encoder input column and decoder output row
  // (optimizer moments too) with the unused slot `slot`.
  void move_option(int option, int slot);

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
  std::unique_ptr<DecoderEnsemble> ensemble_;  // with disagreement_bonus > 0 only
  OptionCurriculum curriculum_;
  BetaSchedule beta_;
  OptionConfusion confusion_;
  MergedOptionRule merged_rule_;
  uint64_t options_moved_ = 0;  // each took the unused slot max_options - 1 - (moves before it)
  uint64_t moves_at_ceiling_ = 0;  // of those, moved with K at the curriculum's ceiling
  uint64_t updates_ = 0;
  uint64_t episodes_ = 0;
  std::vector<std::deque<uint8_t>> decoded_right_;  // per option, the latest outcomes
  std::deque<double> recent_empowerment_;
  bool checkpoint_requested_ = false;
  bool grew_ = false;   // K grew at the last update
  bool moved_ = false;  // an option moved at the last update
  double best_reached_ = -1.0;
  double best_empowerment_ = -1e30;
};

}  // namespace irvic::methods
