// a2c.entropy_loss_coef adds -coef * H(pi) to the loss: from the same
// parameters and the same rollouts, a learner with the entropy loss keeps a
// more random policy than one without it. A one-room MultiRoom reaches the
// goal often, so the policy gradient alone drives the policy away from uniform.
#include <gtest/gtest.h>

#include "common/methods/goal/goal_a2c.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;

namespace {
// Entropy of the policy after `updates` updates on rollouts of one fixed
// behaviour policy (the learner's initial parameters).
double entropy_after_updates(float entropy_loss_coef, int updates) {
  auto cfg = config::parse_run_config("env { name: 'MultiRoom-N1-S4-V3' max_steps: 7 } a2c { batch_envs: 8 "
                                      "rollout_steps: 5 lr: 0.003 normalize_advantages: false entropy_loss_coef: " +
                                          std::to_string(entropy_loss_coef) + " }",
                                      "test");
  config::validate(cfg);
  methods::GoalLearner learner(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  rollouts.policy().set_parameters({0, learner.parameters(), learner.parameter_count(), {}});
  double entropy = 0;
  for (int u = 0; u <= updates; ++u) entropy = irvic::testing::metric(learner.update(rollouts.next(0)), "entropy");
  return entropy;
}
}  // namespace

TEST(EntropyLossTest, EntropyLossKeepsThePolicyMoreRandom) {
  const double without = entropy_after_updates(0.0f, 40);
  const double with = entropy_after_updates(100.0f, 40);
  // Measured: 0.42 without, 1.946 (log 7 = 1.9459) with.
  EXPECT_GT(with, without + 0.5) << "entropy without the loss " << without << ", with " << with;
}

namespace {
// Option discovery with the reference gate forced open at update 3 (every
// empowerment exceeds -1 nats), each learner on its own rollouts.
struct GatedOptionRun {
  explicit GatedOptionRun(float entropy_loss_after_gate)
      : cfg(config::parse_run_config(
            "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
            "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 lr: 0.003 } "
            "method { options { hidden: 16 z_dim: 4 entropy_loss_after_gate: " +
                std::to_string(entropy_loss_after_gate) +
                " beta_schedule { kind: REFERENCE gate_empowerment: -1 gate_window_updates: 1 "
                "gate_check_interval: 3 } } }",
            "test")),
        learner((config::validate(cfg), methods::make_learner_method(cfg))),
        rollouts(cfg, 5) {}
  methods::Metrics update(uint64_t version) {
    rollouts.policy().set_parameters(
        {version, learner->parameters(), learner->parameter_count(), learner->actor_state()});
    return learner->update(rollouts.next(version));
  }
  std::vector<float> parameters() const {
    return {learner->parameters(), learner->parameters() + learner->parameter_count()};
  }
  proto::RunConfig cfg;
  std::unique_ptr<methods::LearnerMethod> learner;
  irvic::testing::GoalRollouts rollouts;
};
}  // namespace

TEST(EntropyLossTest, EntropyLossAfterGateChangesNothingBeforeTheGateAndKeepsThePolicyRandomAfterIt) {
  GatedOptionRun without(0.0f), with(100.0f);
  for (uint64_t version = 0; version < 3; ++version) {
    // The metric is read after the update: the gate opens at the end of update 3.
    EXPECT_EQ(irvic::testing::metric(without.update(version), "z_noise"), version == 2 ? 1.0 : 0.0)
        << "update " << version + 1;
    with.update(version);
    EXPECT_EQ(without.parameters(), with.parameters()) << "the loss acted before the gate, update " << version + 1;
  }
  without.update(3);
  with.update(3);
  EXPECT_NE(without.parameters(), with.parameters()) << "update 4 comes after the gate and carries the loss";
  double entropy_without = 0, entropy_with = 0;
  for (uint64_t version = 4; version < 40; ++version) {
    entropy_without = irvic::testing::metric(without.update(version), "entropy");
    entropy_with = irvic::testing::metric(with.update(version), "entropy");
  }
  // Measured (AMD EPYC): 0.019 without, 1.945 with.
  EXPECT_GT(entropy_with, entropy_without + 0.2) << "without " << entropy_without << ", with " << entropy_with;
}
