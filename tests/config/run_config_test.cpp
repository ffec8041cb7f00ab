#include <gtest/gtest.h>

#include <filesystem>

#include "common/config/run_config.h"

using namespace irvic;
using config::ConfigError;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(RunConfigTest, DefaultsFillEveryFieldAndTheGoalMethod) {
  const auto c = config::parse_run_config("name: 'x'", "test");
  EXPECT_EQ(c.name(), "x");
  EXPECT_TRUE(c.method().has_goal());
  EXPECT_FLOAT_EQ(c.a2c().lr(), 7e-4f);
  EXPECT_FLOAT_EQ(c.a2c().gamma(), 0.99f);
  EXPECT_FLOAT_EQ(c.a2c().gae_lambda(), 0.95f);
  EXPECT_FLOAT_EQ(c.a2c().max_grad_norm(), 0.5f);
  EXPECT_FLOAT_EQ(c.a2c().entropy_reward_alpha(), 1e-3f);
  EXPECT_FLOAT_EQ(c.a2c().entropy_loss_coef(), 0.0f);
  EXPECT_EQ(c.runtime().max_policy_lag(), 0);
  EXPECT_EQ(c.runtime().learner_url(), "tcp://127.0.0.1:5555");
  EXPECT_NO_THROW(config::validate(c));
}

TEST(RunConfigTest, UnknownFieldInAFileIsAnErrorWithItsPosition) {
  const std::string e = error_of([] { config::parse_run_config("a2c {\n  lrr: 3\n}\n", "cfg.pbtxt"); });
  EXPECT_TRUE(contains(e, "cfg.pbtxt:2:")) << e;
  EXPECT_TRUE(contains(e, "lrr")) << e;
}

TEST(RunConfigTest, OverridesSetScalarsByPath) {
  auto c = config::parse_run_config("", "test");
  config::apply_overrides(c, {"a2c.lr=0.001", "runtime.learner_url=inproc://x", "env.doors_open=true",
                              "method.goal.hidden=64", "seed=9"});
  EXPECT_FLOAT_EQ(c.a2c().lr(), 0.001f);
  EXPECT_EQ(c.runtime().learner_url(), "inproc://x");
  EXPECT_TRUE(c.env().doors_open());
  EXPECT_EQ(c.method().goal().hidden(), 64);
  EXPECT_EQ(c.seed(), 9u);
}

TEST(RunConfigTest, BadOverridesNameTheField) {
  auto c = config::parse_run_config("", "test");
  EXPECT_TRUE(contains(error_of([&] { config::apply_override(c, "a2c.lrr=1"); }), "'a2c.lrr'"));
  EXPECT_TRUE(contains(error_of([&] { config::apply_override(c, "a2c.lr=fast"); }), "'a2c.lr'"));
  EXPECT_TRUE(contains(error_of([&] { config::apply_override(c, "a2c=1"); }), "is a message"));
  EXPECT_TRUE(contains(error_of([&] { config::apply_override(c, "seed.x=1"); }), "is a scalar"));
  EXPECT_TRUE(contains(error_of([&] { config::apply_override(c, "noequals"); }), "field.path=value"));
}

TEST(RunConfigTest, ValidationNamesTheInvalidField) {
  auto check = [](const std::string& assignment, const std::string& field) {
    auto c = config::parse_run_config("", "test");
    config::apply_override(c, assignment);
    const std::string e = error_of([&] { config::validate(c); });
    EXPECT_TRUE(contains(e, field)) << assignment << " -> " << e;
  };
  check("a2c.lr=-1", "a2c.lr");
  check("a2c.gamma=1.5", "a2c.gamma");
  check("a2c.batch_envs=0", "a2c.batch_envs");
  check("a2c.entropy_loss_coef=-0.01", "a2c.entropy_loss_coef");
  check("runtime.max_policy_lag=-1", "runtime.max_policy_lag");
  check("runtime.envs_per_actor=5000", "runtime.envs_per_actor");
  check("runtime.actor_timeout_s=0.5", "runtime.actor_timeout_s");
  check("env.name=MultiRoom-N2", "env");
  check("env.spawn=everywhere", "env");
  check("env.goal=false", "env");
  check("method.goal.bonus.kind=IRVIC", "method.goal.bonus.pretrained_run");
  check("method.goal.bonus.kappa=-0.1", "method.goal.bonus.kappa");
  check("method.goal.bonus.random_options=0", "method.goal.bonus.random_options");
  check("evaluation.episodes=0", "evaluation.episodes");
  check("env.start_direction=4", "env");
  check("env.random_cutoff_prob=1", "env");
  check("a2c.trace_clip=0", "a2c.trace_clip");
  {
    auto c = config::parse_run_config("a2c { off_policy_correction: VTRACE importance_clip: 0 }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "a2c.importance_clip"));
    c.mutable_a2c()->set_importance_clip(1);
    EXPECT_NO_THROW(config::validate(c)) << "V-trace on the goal A2C";
  }
  {
    auto c = config::parse_run_config(
        "env { goal: false max_steps: 30 } a2c { rollout_steps: 30 off_policy_correction: VTRACE } method { options {} }",
        "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "a2c.off_policy_correction"));
  }
  {
    // The entropy loss after the gate needs the gate: the REFERENCE schedule, not DIAYN.
    const std::string options = "env { goal: false max_steps: 30 } a2c { rollout_steps: 30 } method { options { ";
    auto c = config::parse_run_config(options + "entropy_loss_after_gate: -0.01 } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.entropy_loss_after_gate"));
    c = config::parse_run_config(options + "entropy_loss_after_gate: 0.003 beta_schedule { kind: CONSTANT } } }",
                                 "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.entropy_loss_after_gate"));
    c = config::parse_run_config(options + "entropy_loss_after_gate: 0.003 objective: DIAYN } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.entropy_loss_after_gate"));
    c = config::parse_run_config(options + "entropy_loss_after_gate: 0.003 beta_schedule { kind: REFERENCE } } }",
                                 "test");
    EXPECT_NO_THROW(config::validate(c)) << "IR-VIC with the reference schedule";
    c = config::parse_run_config(options + "curriculum_patience_updates: -1 } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.curriculum_patience_updates"));
    c = config::parse_run_config(options + "curriculum_growth_options: -1 } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.curriculum_growth_options"));
    c = config::parse_run_config(options + "curriculum_max_options: 33 } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.curriculum_max_options"));
    c = config::parse_run_config(options + "curriculum_max_options: 1 } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "method.options.curriculum_max_options"));
    c = config::parse_run_config(options + "curriculum_max_options: 11 curriculum_patience_updates: 1000 } }", "test");
    EXPECT_NO_THROW(config::validate(c));
  }
  {
    auto c = config::parse_run_config("env { layouts { fixed: true fresh_train_layouts: true } }", "test");
    EXPECT_TRUE(contains(error_of([&] { config::validate(c); }), "env.layouts.fresh_train_layouts"));
  }
}

TEST(RunConfigTest, TheAuthorsTransferSettingsReachTheEnvAndItsLayouts) {
  auto c = config::parse_run_config(
      "env { start_direction: 0 random_cutoff_prob: 1e-4 layouts { fresh_train_layouts: true } }", "test");
  config::validate(c);
  const env::EnvSpec s = config::env_spec(c);
  EXPECT_EQ(s.start_direction, 0);
  EXPECT_NEAR(s.random_cutoff_prob, 1e-4, 1e-9);
  EXPECT_TRUE(config::layout_choice(c).fresh);
  EXPECT_FALSE(config::evaluation_layout_choice(c, env::LayoutSplit::Validation).fresh)
      << "held-out layouts stay the fixed lists";
}

// Run dirs and checkpoints keep their config as to_text: every committed
// config must come back from it bit for bit (floats such as 3e-4 included).
TEST(RunConfigTest, EveryCommittedConfigComesBackFromItsTextUnchanged) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(IRVIC_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".pbtxt") continue;
    const auto c = config::load_run_config(entry.path().string());
    const std::string text = config::to_text(c);
    const auto back = config::parse_run_config(text, "round trip");
    EXPECT_EQ(back.SerializeAsString(), c.SerializeAsString()) << entry.path();
    EXPECT_EQ(config::to_text(back), text) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 9) << "the configs/ folder holds the quick start, transfer and pretraining configs";
}

TEST(RunConfigTest, EnvSpecAndLayoutChoiceFollowTheConfig) {
  auto c = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S6-V3' doors_open: true spawn: 'first_room' goal: false max_steps: 30 "
      "layouts { fixed: true fixed_seed: 42 } }",
      "test");
  const env::EnvSpec s = config::env_spec(c);
  EXPECT_EQ(s.view_size, 3);
  EXPECT_TRUE(s.doors_open);
  EXPECT_EQ(s.spawn, env::Spawn::FirstRoom);
  EXPECT_FALSE(s.goal);
  EXPECT_EQ(s.max_steps, 30);
  const env::LayoutChoice l = config::layout_choice(c);
  EXPECT_EQ(l.mode, env::LayoutChoice::Mode::Fixed);
  EXPECT_EQ(l.fixed_seed, 42u);
  auto e = config::evaluation_layout_choice(config::parse_run_config("", "t"), env::LayoutSplit::Test);
  EXPECT_EQ(e.split, env::LayoutSplit::Test);
  EXPECT_TRUE(e.sequential);
}
