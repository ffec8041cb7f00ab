#pragma once
// A method = its networks + what an actor computes per step + the learner's
// loss + its metrics. Transport, batching and the update loop only see these
// interfaces (and no torch), so new methods slot in without touching them.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/bonus/frozen_model.h"
#include "common/bonus/state_bonus.h"
#include "common/env/encoding.h"
#include "common/env/vector_env.h"
#include "common/methods/learner_group.h"
#include "common/models/gru_init.h"
#include "common/rollout/method_state.h"
#include "common/rollout/rollout.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

using rollout::MethodState;
using rollout::NamedArray;
using rollout::find_array;

struct ParameterView {
  uint64_t version = 0;
  const float* flat = nullptr;
  int64_t size = 0;
  std::vector<NamedArray> state;
};

using Metrics = std::vector<std::pair<std::string, double>>;
// The metric by which a method tells the learner that an update was skipped
// (1: a non-finite loss or gradient, nothing applied) or applied (0).
inline constexpr const char* kUpdateSkipped = "update_skipped";

// What an actor policy's exploration bonus has cost so far (the runtime
// benchmark's split of the actors' time).
struct BonusCosts {
  double seconds = 0;
  bonus::BonusCacheCounts cache;
};

class ActorPolicy {
 public:
  virtual ~ActorPolicy() = default;
  virtual BonusCosts bonus_costs() const { return {}; }
  // Rollout fields beyond rollout::common_fields().
  virtual std::vector<rollout::FieldSpec> extra_fields() const = 0;
  virtual std::string model_signature() const = 0;
  virtual void set_parameters(const ParameterView& params) = 0;
  // Before step 0 of a rollout (e.g. record the recurrent state).
  virtual void begin_rollout(const env::VectorEnv& envs, rollout::Rollout& rollout) = 0;
  // obs: [M][obs_size] at step t. Writes M actions and the behaviour log-prob
  // (and any extra field) of step t.
  virtual void act(const float* obs, int t, int32_t* actions, rollout::Rollout& rollout) = 0;
  // After the envs stepped (envs.done()[i]: env i's episode ended and it was
  // reset).
  virtual void after_step(const env::VectorEnv& envs, int t, rollout::Rollout& rollout) = 0;
};

// B env trajectories of T steps: every field concatenated along the env axis,
// and the observations encoded, [T+1][B][obs_size].
struct Batch {
  explicit Batch(std::vector<rollout::FieldSpec> specs, int num_steps, int num_envs, int obs_size)
      : data(std::move(specs), num_steps, num_envs),
        observations(static_cast<size_t>(num_steps + 1) * num_envs * obs_size),
        global_envs(num_envs) {}
  rollout::Rollout data;
  std::vector<float> observations;
  // The envs of this update over every data-parallel rank's batch (B with
  // one learner): what the batch means are over.
  int64_t global_envs;
};

class LearnerMethod {
 public:
  virtual ~LearnerMethod() = default;
  virtual std::vector<rollout::FieldSpec> extra_fields() const = 0;
  virtual std::string model_signature() const = 0;
  virtual const float* parameters() const = 0;
  virtual int64_t parameter_count() const = 0;
  // Sent to actors with every parameter version.
  virtual std::vector<NamedArray> actor_state() const = 0;
  // One update; returns its metrics, always the same names in the same order.
  virtual Metrics update(const Batch& batch) = 0;
  // Everything beyond the parameters that a resumed run needs.
  virtual MethodState checkpoint_state() const = 0;
  virtual void restore(const std::vector<float>& parameters, const MethodState& state) = 0;
  // The metric the progress line shows for this method.
  virtual std::string headline_metric() const = 0;
  // True once after an update whose parameters deserve a checkpoint of their
  // own (the option count grew).
  virtual bool checkpoint_requested() { return false; }
  // True when the current parameters are the best transfer artifact so far;
  // `description` gets a JSON object saying why (K, options reached, ...).
  virtual bool artifact_improved(std::string* description) {
    (void)description;
    return false;
  }
};

// For method implementations: the observation layout of a run's env.
env::ObservationLayout observation_layout(const proto::RunConfig& config);
// networks.gru_init: how a learner initializes its GRUs (actors load theirs).
models::GruInit gru_init(const proto::RunConfig& config);

// Through the method's registry entry (common/methods/registry.h).
// `frozen`: the model behind a transfer run's exploration bonus, as the
// learner served it (nullptr when there is none). Torch-free; the learner's
// make_learner_method is in common/methods/learner_registry.h.
std::unique_ptr<ActorPolicy> make_actor_policy(const proto::RunConfig& config, int num_envs, uint64_t seed,
                                               const bonus::FrozenModel* frozen = nullptr);

}  // namespace irvic::methods
