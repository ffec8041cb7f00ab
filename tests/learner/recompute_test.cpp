// The learner recomputes exactly what the actor did: with the actor holding
// the learner's parameters, the learner's log-probs of the sampled actions
// equal the behaviour log-probs shipped in the rollout, across GRU state
// carried between rollouts and episodes ending inside them.
#include <gtest/gtest.h>

#include "common/methods/goal/goal_a2c.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;

TEST(RecomputeTest, LearnerLogProbsMatchTheActorsBehaviourLogProbs) {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 7 } a2c { batch_envs: 8 rollout_steps: 5 }", "test");
  config::validate(cfg);
  methods::GoalLearner learner(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  int episodes = 0;
  for (uint64_t version = 0; version < 6; ++version) {
    rollouts.policy().set_parameters({version, learner.parameters(), learner.parameter_count(), {}});
    const double gap = irvic::testing::metric(learner.update(rollouts.next(version)), "logp_gap");
    episodes += rollouts.episodes_in_last();
    EXPECT_GE(gap, 0.0);
    EXPECT_LT(gap, 1e-5) << "version " << version;
  }
  EXPECT_GE(episodes, 8) << "episodes must end inside rollouts for this test to mean something";
}
