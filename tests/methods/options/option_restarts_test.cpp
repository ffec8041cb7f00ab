// Option discovery that starts over when its curriculum has not reached the
// ceiling in time: the first attempt is the run without restarts, a restart
// is a fresh learner seeded with restart_seed, at most max_restarts of them,
// and a checkpoint resumes the attempt it was taken in.
#include "common/methods/options/option_restarts.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "common/config/run_config.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;
using irvic::testing::metric;

namespace {

// K cannot pass 2 in a few updates (the curriculum judges a 200-update window), under the ceiling 4.
proto::RunConfig config_with(const std::string& options) {
  auto cfg = config::parse_run_config(
      "seed: 7 env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } method { options { hidden: 16 z_dim: 4 "
      "max_options: 4 " +
          options + " } }",
      "test");
  config::validate(cfg);
  return cfg;
}

bool same_parameters(const methods::LearnerMethod& a, const methods::LearnerMethod& b) {
  return a.parameter_count() == b.parameter_count() &&
         std::memcmp(a.parameters(), b.parameters(), sizeof(float) * static_cast<size_t>(a.parameter_count())) == 0;
}

}  // namespace

TEST(OptionRestarts, WithoutARestartDueTheRunIsTheOptionLearnersUpdateForUpdate) {
  const auto cfg = config_with("restart_unless_ceiling_within_updates: 100");
  methods::RestartingOptionLearner restarting(cfg);
  methods::OptionLearner plain(cfg);
  ASSERT_TRUE(same_parameters(restarting, plain));
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  for (uint64_t v = 0; v < 6; ++v) {
    rollouts.policy().set_parameters({v, plain.parameters(), plain.parameter_count(), plain.actor_state()});
    const methods::Batch& batch = rollouts.next(v);
    const auto mr = restarting.update(batch);
    const auto mp = plain.update(batch);
    ASSERT_EQ(metric(mr, "policy_loss"), metric(mp, "policy_loss")) << "update " << v;
    ASSERT_EQ(metric(mr, "option_restarts"), 0.0);
    ASSERT_TRUE(same_parameters(restarting, plain)) << "update " << v;
  }
}

TEST(OptionRestarts, StartsOverFromAFreshSeedWhenUnderTheCeilingAtMostMaxRestartsTimes) {
  const auto cfg = config_with("restart_unless_ceiling_within_updates: 3 max_restarts: 2");
  methods::RestartingOptionLearner learner(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  std::vector<double> restarts;
  for (uint64_t v = 0; v < 10; ++v) {
    rollouts.policy().set_parameters({v, learner.parameters(), learner.parameter_count(), learner.actor_state()});
    const auto m = learner.update(rollouts.next(v));
    restarts.push_back(metric(m, "option_restarts"));
    if (v == 2) {
      EXPECT_TRUE(learner.checkpoint_requested()) << "a new attempt gets a checkpoint of its own";
      EXPECT_EQ(learner.attempt().updates(), 0u);
      EXPECT_EQ(learner.attempt().num_options(), 2);
      auto fresh_cfg = cfg;
      fresh_cfg.set_seed(methods::restart_seed(cfg.seed(), 1));
      methods::OptionLearner fresh(fresh_cfg);
      EXPECT_TRUE(same_parameters(learner, fresh)) << "the second attempt is a learner of the restart seed";
      methods::OptionLearner first(cfg);
      EXPECT_FALSE(same_parameters(learner, first));
    }
  }
  EXPECT_EQ(restarts, (std::vector<double>{0, 0, 1, 1, 1, 2, 2, 2, 2, 2})) << "3 updates per attempt, then the last runs on";
  EXPECT_EQ(learner.attempt().updates(), 4u);
}

TEST(OptionRestarts, RestartSeedsDifferFromEveryOtherRunsFirstSeed) {
  EXPECT_EQ(methods::restart_seed(11, 0), 11u);
  EXPECT_NE(methods::restart_seed(11, 1), methods::restart_seed(11, 2));
  for (uint64_t s = 0; s < 1000; ++s) EXPECT_GE(methods::restart_seed(s, 1), 1000u);
}

TEST(OptionRestarts, ACheckpointResumesTheAttemptItWasTakenIn) {
  const auto cfg = config_with("restart_unless_ceiling_within_updates: 3 max_restarts: 2");
  methods::RestartingOptionLearner learner(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  for (uint64_t v = 0; v < 4; ++v) {
    rollouts.policy().set_parameters({v, learner.parameters(), learner.parameter_count(), learner.actor_state()});
    learner.update(rollouts.next(v));
  }
  ASSERT_EQ(learner.restarts(), 1u);
  const std::vector<float> parameters(learner.parameters(), learner.parameters() + learner.parameter_count());
  methods::RestartingOptionLearner resumed(cfg);
  resumed.restore(parameters, learner.checkpoint_state());
  EXPECT_EQ(resumed.restarts(), 1u);
  EXPECT_EQ(resumed.attempt().updates(), 1u);
  EXPECT_TRUE(same_parameters(resumed, learner));
  rollouts.policy().set_parameters({4, learner.parameters(), learner.parameter_count(), learner.actor_state()});
  const auto& batch = rollouts.next(4);
  const auto ml = learner.update(batch);
  const auto mr = resumed.update(batch);
  EXPECT_EQ(metric(mr, "option_restarts"), 1.0);
  EXPECT_EQ(metric(ml, "inference_loss"), metric(mr, "inference_loss"));
  EXPECT_EQ(resumed.attempt().updates(), learner.attempt().updates());
}
