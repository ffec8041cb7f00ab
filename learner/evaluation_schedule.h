#pragma once
// Held-out evaluation over a goal-driven run: validation every
// evaluation.interval_env_steps, keeping the best-by-validation parameters
// (by average return), and at the end of the budget the final and the best
// parameters on the test layouts. Writes <run dir>/evaluation.csv (every
// evaluation) and evaluation.json (the end); the best survives a resume
// through the checkpoint.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/methods/method.h"
#include "common/wire/checkpoint_codec.h"
#include "learner/evaluator.h"

namespace irvic::learner {

class EvaluationSchedule {
 public:
  // Null when the config asks for no evaluation (interval 0). elapsed_s is
  // the run's clock, written beside each evaluation.
  static std::unique_ptr<EvaluationSchedule> make(const proto::RunConfig& config, std::string run_dir,
                                                  std::function<double()> elapsed_s);

  // The first validation comes at the next interval after env_steps (a resumed run's).
  void start_at(uint64_t env_steps);
  // Validates `current` when env_steps has reached the next interval.
  void maybe_validate(const methods::ParameterView& current, uint64_t env_steps);
  // The final parameters (`current`) and the best on the test layouts.
  void final_test(const methods::ParameterView& current, uint64_t env_steps);

  // The best so far, for the checkpoint, and back from one (ignored when its
  // parameters are not the model's size).
  std::optional<wire::BestByValidation> checkpoint_state() const;
  void restore(const std::optional<wire::BestByValidation>& best, int64_t parameter_count);

 private:
  EvaluationSchedule(const proto::RunConfig& config, std::string run_dir, std::function<double()> elapsed_s);
  void append(const std::string& split, const std::string& parameters, uint64_t version, uint64_t env_steps,
              const EvaluationResult& r) const;

  const proto::RunConfig& config_;
  std::string run_dir_;
  std::function<double()> elapsed_s_;
  Evaluator validator_, tester_;
  uint64_t next_validation_steps_ = 0;
  std::optional<wire::BestByValidation> best_;
};

}  // namespace irvic::learner
