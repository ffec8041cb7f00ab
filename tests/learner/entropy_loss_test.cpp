// a2c.entropy_loss_coef adds -coef * H(pi) to the loss: from the same
// parameters and the same rollouts, a learner with the entropy loss keeps a
// more random policy than one without it. A one-room MultiRoom reaches the
// goal often, so the policy gradient alone drives the policy away from uniform.
#include <gtest/gtest.h>

#include "common/methods/goal/goal_a2c.h"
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
