#pragma once
// The A2C pieces every method's loss is built from
// (shared/design/algorithm.md sections 3 and 4).
#include <torch/torch.h>

#include <string>
#include <vector>

#include "common/env/random.h"
#include "common/methods/learner_group.h"
#include "common/methods/method.h"
#include "common/models/flat_parameters.h"
#include "common/rollout/method_state.h"
#include "common/rollout/rollout.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

// Seeds torch (returns 0, so that a learner's first member can seed before
// its networks are built).
int seed_torch(uint64_t seed);

// A rollout field as a tensor of `shape`, without a copy (the rollout must
// outlive it).
torch::Tensor field_tensor(const rollout::Rollout& r, const std::string& name, torch::ScalarType type,
                           std::vector<int64_t> shape);

// This learner's part in an update. With data-parallel learners a batch
// mean is the mean over every rank's envs: each rank's mean weighted by
// envs / global_envs and summed over the ranks. One learner: group nullptr,
// weight 1.
struct BatchShare {
  LearnerGroup* group = nullptr;
  double envs = 0;
  double global_envs = 0;
  double weight() const { return envs / global_envs; }
};
BatchShare batch_share(LearnerGroup* group, const Batch& batch);

// Generalized advantage estimation. rewards, dones: [T, B]; values: [T+1, B]
// (the last row bootstraps). An episode end (done, time limits included) cuts
// both the bootstrap and the trace. Returns advantages [T, B].
torch::Tensor gae(const torch::Tensor& rewards, const torch::Tensor& values, const torch::Tensor& dones, double gamma,
                  double lambda);

// (x - mean) / (std + 1e-8) at each time step across the batch; x: [T, B].
// With a group, the mean and std are over every rank's batch.
torch::Tensor normalize_per_step(const torch::Tensor& x, const BatchShare& share = {});

// min(clip, exp(logp - behaviour_logp)), detached; ones when clip <= 0.
torch::Tensor truncated_importance_weights(const torch::Tensor& logp, const torch::Tensor& behaviour_logp,
                                           double clip);

// V-trace (IMPALA) on one batch, without gradients. rewards, dones,
// log_ratio (log pi - log mu) [T, B]; values [T+1, B] (the last row
// bootstraps); an episode end cuts bootstrap and trace as in gae(). rho =
// min(rho_clip, pi/mu), c = lambda * min(c_clip, pi/mu).
struct VTrace {
  torch::Tensor vs;                 // [T, B] value targets
  torch::Tensor policy_advantages;  // [T, B] r_t + gamma v_{s+1} - V(x_t) (not yet weighted by rho)
  torch::Tensor rhos;               // [T, B]
};
VTrace vtrace(const torch::Tensor& rewards, const torch::Tensor& values, const torch::Tensor& dones,
              const torch::Tensor& log_ratio, double gamma, double lambda, double rho_clip, double c_clip);

// The actor-critic part of an A2C loss: GAE advantages of the shaped rewards
// [T, B] against values [T+1, B] (which keep their graph), optionally
// normalized per step, truncated importance weights of logp [T, B] against the
// behaviour's, and the value regression to the GAE returns; or, with
// a2c.off_policy_correction VTRACE, V-trace's advantages, weights and targets. A defined
// loss_mask [T, B] multiplies both terms per step (the means stay over T * B).
// `share` makes the normalization span every data-parallel rank's batch.
struct ActorCriticLoss {
  torch::Tensor policy_loss;
  torch::Tensor value_loss;
  torch::Tensor weights;
};
ActorCriticLoss actor_critic_loss(const torch::Tensor& shaped, const torch::Tensor& values, const torch::Tensor& dones,
                                  const torch::Tensor& logp, const torch::Tensor& behaviour_logp,
                                  const proto::A2CConfig& a2c, const torch::Tensor& loss_mask = {},
                                  const BatchShare& share = {});

// The actor-critic part of every method's loss: policy + value_loss_coef *
// value - entropy_loss_coef * entropy.
torch::Tensor actor_critic_objective(const torch::Tensor& policy_loss, const torch::Tensor& value_loss,
                                     const torch::Tensor& entropy, const proto::A2CConfig& a2c);

// One optimizer step on `loss`: gradients, their norm clipped to max_norm,
// RMSprop. Returns the norm before clipping. A non-finite loss or gradient
// norm skips the step (parameters and optimizer state stay as they were) and
// returns a non-finite norm: see update_skipped_metric. With a group, the
// gradients are weighted by the share and summed over the ranks before the
// clip, so every rank applies the same step (or every rank skips it).
float apply_loss(const torch::Tensor& loss, models::FlatParameters& params, models::FlatRmsProp& optimizer,
                 float max_norm, const BatchShare& share = {});

// Whether a step with this loss and these gradient norms may be applied.
bool finite_step(const torch::Tensor& loss, const std::vector<float>& grad_norms);

// The metrics every actor-critic method reports first, in this order.
Metrics actor_critic_metrics(const ActorCriticLoss& loss, const torch::Tensor& entropy, float grad_norm,
                             const torch::Tensor& logp, const torch::Tensor& behaviour_logp);

// RMSprop's running average as checkpoint state, and back (checked against
// the model's size).
void save_rmsprop(const models::FlatRmsProp& optimizer, rollout::MethodState& state);
void restore_rmsprop(models::FlatRmsProp& optimizer, const rollout::MethodState& state, int64_t parameter_count);

}  // namespace irvic::methods
