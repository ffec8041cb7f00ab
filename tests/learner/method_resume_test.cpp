// A method restored from its checkpoint continues exactly where it stopped:
// after a round trip through the checkpoint codec, the restored learner and
// the original one make the same updates, bit for bit, for the goal A2C,
// InfoBot and option discovery (whose curriculum and beta schedule hold
// counts and histories that must survive at full precision).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/wire/checkpoint_codec.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;

namespace {

proto::RunConfig config_for(const std::string& text) {
  auto cfg = config::parse_run_config(text, "test");
  config::validate(cfg);
  return cfg;
}

void expect_resumes_exactly(const proto::RunConfig& cfg) {
  auto original = methods::make_learner_method(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 9);
  auto update = [&](methods::LearnerMethod& learner, uint64_t version) -> methods::Batch& {
    rollouts.policy().set_parameters(
        {version, learner.parameters(), learner.parameter_count(), learner.actor_state()});
    return rollouts.next(version);
  };
  for (uint64_t version = 0; version < 6; ++version) original->update(update(*original, version));

  wire::CheckpointData d;
  d.version = 6;
  d.parameters.assign(original->parameters(), original->parameters() + original->parameter_count());
  d.method_state = original->checkpoint_state();
  d.rng_state = {1, 2, 3, 4};
  const wire::CheckpointData back = wire::decode_checkpoint(wire::encode_checkpoint(d));
  auto restored = methods::make_learner_method(cfg);
  restored->restore(back.parameters, back.method_state);

  for (uint64_t version = 6; version < 10; ++version) {
    methods::Batch& batch = update(*original, version);
    const methods::Metrics a = original->update(batch);
    const methods::Metrics b = restored->update(batch);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      if (std::isnan(a[i].second) && std::isnan(b[i].second)) continue;  // e.g. an option no episode drew
      EXPECT_EQ(a[i].second, b[i].second) << a[i].first << " at " << version;
    }
    ASSERT_EQ(original->parameter_count(), restored->parameter_count());
    EXPECT_EQ(std::memcmp(original->parameters(), restored->parameters(),
                          sizeof(float) * static_cast<size_t>(original->parameter_count())),
              0)
        << "parameters after update " << version;
  }
}

}  // namespace

TEST(MethodResumeTest, GoalA2cContinuesExactlyFromItsCheckpoint) {
  expect_resumes_exactly(
      config_for("env { name: 'MultiRoom-N2-S4-V3' max_steps: 7 } "
                 "a2c { batch_envs: 8 rollout_steps: 5 linear_lr_decay: true } runtime { total_env_steps: 1000 }"));
}

TEST(MethodResumeTest, InfoBotContinuesExactlyFromItsCheckpoint) {
  expect_resumes_exactly(config_for(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 7 } a2c { batch_envs: 8 rollout_steps: 5 } "
      "method { infobot { hidden: 16 z_dim: 4 beta_delay_env_steps: 80 beta_ramp_env_steps: 200 } }"));
}

TEST(MethodResumeTest, OptionDiscoveryContinuesExactlyFromItsCheckpoint) {
  expect_resumes_exactly(config_for(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } "
      "method { options { hidden: 16 z_dim: 4 } }"));
}

TEST(MethodResumeTest, OptionDiscoveryMovingMergedOptionsContinuesExactlyFromItsCheckpoint) {
  // Confusion reports every 2 updates; options move at updates 4 and 6,
  // before the checkpoint, and 8, after it.
  expect_resumes_exactly(config_for(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } "
      "method { options { hidden: 16 z_dim: 4 max_options: 8 curriculum_max_options: 4 curriculum_interval: 2 "
      "curriculum_window: 2 curriculum_threshold: 0.01 merged_option_threshold: 0.01 merged_option_reports: 1 "
      "stratified_options: true } }"));
}

TEST(MethodResumeTest, OptionDiscoveryWithTheDisagreementBonusContinuesExactlyFromItsCheckpoint) {
  // The decoder ensemble's parameters and Adam moments go through the
  // checkpoint, and options moving before and after it swap its rows too.
  expect_resumes_exactly(config_for(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } "
      "method { options { hidden: 16 z_dim: 4 max_options: 8 curriculum_max_options: 4 curriculum_interval: 2 "
      "curriculum_window: 2 curriculum_threshold: 0.01 merged_option_threshold: 0.01 merged_option_reports: 1 "
      "stratified_options: true disagreement_bonus: 1 disagreement_members: 3 } }"));
}
