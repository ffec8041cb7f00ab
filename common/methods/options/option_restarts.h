#pragma once
// Option discovery that starts over from a fresh initialization when its
// curriculum has not reached the ceiling in time
// (method.options.restart_unless_ceiling_within_updates): whether a run's
// options separate is mostly decided by its initialization, early (results/
// log.md, "Tuning round 3"). Every attempt but the first seeds torch with
// restart_seed(seed, attempt); the first is the run without restarts.
#include <cstdint>
#include <memory>

#include "common/methods/options/option_discovery.h"

namespace irvic::methods {

uint64_t restart_seed(uint64_t run_seed, uint64_t restarts);

class RestartingOptionLearner final : public LearnerMethod {
 public:
  explicit RestartingOptionLearner(const proto::RunConfig& config);
  std::vector<rollout::FieldSpec> extra_fields() const override { return attempt_->extra_fields(); }
  std::string model_signature() const override { return attempt_->model_signature(); }
  const float* parameters() const override { return attempt_->parameters(); }
  int64_t parameter_count() const override { return attempt_->parameter_count(); }
  std::vector<NamedArray> actor_state() const override { return attempt_->actor_state(); }
  Metrics update(const Batch& batch) override;
  MethodState checkpoint_state() const override;
  void restore(const std::vector<float>& parameters, const MethodState& state) override;
  std::string headline_metric() const override { return attempt_->headline_metric(); }
  bool checkpoint_requested() override;
  bool artifact_improved(std::string* description) override { return attempt_->artifact_improved(description); }

  uint64_t restarts() const { return restarts_; }
  const OptionLearner& attempt() const { return *attempt_; }

 private:
  void start_attempt();

  proto::RunConfig config_;
  uint64_t restarts_ = 0;
  bool restarted_ = false;  // at the last update: ask for a checkpoint of the new attempt
  std::unique_ptr<OptionLearner> attempt_;
};

}  // namespace irvic::methods
