#pragma once
// Held-out evaluation over a goal-driven run: validation every
// evaluation.interval_env_steps, keeping the best-by-validation parameters
// (the paper's rule: highest validation success, ties by average return),
// and at the end of the budget the final and the best parameters on the test
// layouts. Writes <run dir>/evaluation.csv (every evaluation) and
// evaluation.json (the end); the best survives a resume through the
// checkpoint, and a resume cuts the evaluations it redoes.
// Validations run on a thread of their own, on a copy of the parameters, so
// the update never waits for them (at lag 0 the learner's and the actors'
// cores are idle in turn); they run one at a time, in order, and each result
// is the one the same parameters and seed give on the caller's thread.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/methods/method.h"
#include "common/wire/checkpoint_codec.h"
#include "learner/evaluator.h"

namespace irvic::learner {

// Whether a validation result beats the best so far (EvaluationSchedule::kBestRule).
bool better_validation(const EvaluationResult& candidate, const EvaluationResult& best);

class EvaluationSchedule {
 public:
  // How the best-by-validation parameters are chosen, as evaluation.json says.
  static constexpr const char* kBestRule = "validation success, ties by average return";

  // Null when the config asks for no evaluation (interval 0). elapsed_s is
  // the run's clock, written beside each evaluation.
  static std::unique_ptr<EvaluationSchedule> make(const proto::RunConfig& config, std::string run_dir,
                                                  std::function<double()> elapsed_s);
  // Finishes the validations in line first.
  ~EvaluationSchedule();
  EvaluationSchedule(const EvaluationSchedule&) = delete;
  EvaluationSchedule& operator=(const EvaluationSchedule&) = delete;

  // The first validation comes at the next interval after env_steps (a
  // resumed run's). evaluation.csv's rows after env_steps, the evaluations
  // this resume redoes, are cut, so no step is evaluated twice; returns how
  // many.
  size_t start_at(uint64_t env_steps);
  // When env_steps has reached the next interval: a copy of `current` goes
  // in line for validation, and this returns.
  void maybe_validate(const methods::ParameterView& current, uint64_t env_steps);
  // Blocks until every validation in line is done (and written).
  void wait_idle() const;
  // After the validations in line: the final parameters (`current`) and the
  // best on the test layouts.
  void final_test(const methods::ParameterView& current, uint64_t env_steps);

  // With a keeper (evaluation.keep_validated_parameters), each validation's
  // parameters go to it once validated, on the schedule's thread. Set before
  // the first validation.
  using Keeper = std::function<void(uint64_t version, uint64_t env_steps, const std::vector<float>& parameters)>;
  void keep_validated(Keeper keep) { keep_ = std::move(keep); }

  // The best so far, for the checkpoint (after the validations in line, so a
  // checkpoint never lacks one the run has passed), and back from one
  // (ignored when its parameters are not the model's size).
  std::optional<wire::BestByValidation> checkpoint_state() const;
  void restore(const std::optional<wire::BestByValidation>& best, int64_t parameter_count);

 private:
  // A validation in line: the parameters as they were when it came due.
  struct Validation {
    methods::ParameterView view;  // points into parameters
    std::vector<float> parameters;
    uint64_t env_steps = 0;
    double elapsed_s = 0;
  };

  EvaluationSchedule(const proto::RunConfig& config, std::string run_dir, std::function<double()> elapsed_s);
  void schedule_after(uint64_t env_steps);  // the next validation: the first interval past env_steps
  void append(const std::string& split, const std::string& parameters, uint64_t version, uint64_t env_steps,
              double elapsed_s, const EvaluationResult& r) const;
  void validate(const Validation& v);  // on the worker
  void work();

  const proto::RunConfig& config_;
  std::string run_dir_;
  std::function<double()> elapsed_s_;
  Evaluator validator_, tester_;
  uint64_t next_validation_steps_ = 0;
  Keeper keep_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::deque<Validation> in_line_;  // the front one runs on the worker
  bool stopping_ = false;
  std::exception_ptr failure_;  // a validation's exception, rethrown to the learner
  std::optional<wire::BestByValidation> best_;
  std::thread worker_;  // last: it starts once everything above is built
};

}  // namespace irvic::learner
