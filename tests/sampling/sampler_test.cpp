// The sampler records what its envs did, step by step, and nothing else
// decides its rollouts but the seeds and the parameters it is given.
#include "common/sampling/sampler.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"

using namespace irvic;
namespace field = rollout::field;

namespace {

constexpr int kEnvs = 4, kSteps = 12;

proto::RunConfig goal_config() {
  auto cfg = config::parse_run_config("env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 }", "test");
  config::validate(cfg);
  return cfg;
}

sampling::SamplerOptions options(const proto::RunConfig& cfg, uint64_t env_seed, uint64_t policy_seed) {
  sampling::SamplerOptions so;
  so.num_envs = kEnvs;
  so.layouts = config::layout_choice(cfg);
  so.env_seed = env_seed;
  so.policy_seed = policy_seed;
  so.rollout_steps = kSteps;
  return so;
}

void load_initial_parameters(const proto::RunConfig& cfg, sampling::Sampler& sampler) {
  const auto learner = methods::make_learner_method(cfg);
  sampler.policy().set_parameters({0, learner->parameters(), learner->parameter_count(), learner->actor_state()});
}

bool same_fields(const rollout::Rollout& a, const rollout::Rollout& b) {
  for (size_t f = 0; f < a.fields().size(); ++f) {
    if (a.fields()[f].bytes != b.fields()[f].bytes) return false;
  }
  return true;
}

}  // namespace

TEST(SamplerTest, ARolloutRecordsWhatItsEnvsDidStepByStep) {
  const auto cfg = goal_config();
  sampling::Sampler sampler(cfg, options(cfg, 11, 12));
  load_initial_parameters(cfg, sampler);
  const rollout::Rollout& r = sampler.collect(42);

  // The same envs, stepped here with the actions the rollout recorded.
  env::VectorEnv replay(sampling::vector_env_options(cfg, kEnvs, config::layout_choice(cfg), 11));
  replay.reset_all();
  const auto* actions = r.field(field::kActions).as<uint8_t>();
  const auto* rewards = r.field(field::kRewards).as<float>();
  const auto* dones = r.field(field::kDones).as<uint8_t>();
  const auto* positions = r.field(field::kPositions).as<int16_t>();
  const auto* end_positions = r.field(field::kEndPositions).as<int16_t>();
  const auto* views = r.field(field::kViews).as<uint8_t>();
  const size_t view_bytes = 3u * replay.spec().view_size * replay.spec().view_size;
  int ended = 0, successes = 0;
  for (int t = 0; t <= kSteps; ++t) {
    for (int i = 0; i < kEnvs; ++i) {
      const size_t row = static_cast<size_t>(t) * kEnvs + i;
      EXPECT_EQ(positions[2 * row], replay.positions()[2 * i]) << "t " << t << " env " << i;
      EXPECT_EQ(positions[2 * row + 1], replay.positions()[2 * i + 1]) << "t " << t << " env " << i;
      EXPECT_EQ(std::memcmp(views + row * view_bytes, replay.views() + i * view_bytes / 3, view_bytes), 0)
          << "t " << t << " env " << i;
    }
    if (t == kSteps) break;
    std::vector<int32_t> a(kEnvs);
    for (int i = 0; i < kEnvs; ++i) a[i] = actions[t * kEnvs + i];
    replay.step(a.data());
    for (int i = 0; i < kEnvs; ++i) {
      const size_t row = static_cast<size_t>(t) * kEnvs + i;
      EXPECT_EQ(rewards[row], replay.rewards()[i]);
      EXPECT_EQ(dones[row], replay.done()[i]);
      EXPECT_EQ(end_positions[2 * row], replay.step_end_positions()[2 * i]);
      ended += replay.done()[i];
      successes += replay.done()[i] && replay.terminated()[i] && replay.rewards()[i] > 0.0f;
    }
  }
  // max_steps 5 in 12 steps: every env ends at least two episodes.
  EXPECT_GE(ended, 2 * kEnvs);
  EXPECT_EQ(static_cast<int>(r.episodes.size()), ended);
  int recorded_successes = 0;
  for (const auto& e : r.episodes) recorded_successes += e.success;
  EXPECT_EQ(recorded_successes, successes);
  EXPECT_EQ(r.param_version, 42u);
}

TEST(SamplerTest, TheSameSeedsAndParametersGiveTheSameRollouts) {
  const auto cfg = goal_config();
  sampling::Sampler a(cfg, options(cfg, 5, 6)), b(cfg, options(cfg, 5, 6)), other_actions(cfg, options(cfg, 5, 7));
  load_initial_parameters(cfg, a);
  load_initial_parameters(cfg, b);
  load_initial_parameters(cfg, other_actions);
  bool actions_differ = false;
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(same_fields(a.collect(k), b.collect(k))) << "rollout " << k;
    actions_differ |= a.rollout().field(field::kActions).bytes != other_actions.collect(k).field(field::kActions).bytes;
  }
  EXPECT_TRUE(actions_differ) << "another policy seed must sample other actions";
}

TEST(SamplerTest, UnrecordedStepsFollowTheSameTrajectoryAsACollectedRollout) {
  const auto cfg = goal_config();
  sampling::Sampler recorded(cfg, options(cfg, 8, 9)), unrecorded(cfg, options(cfg, 8, 9));
  load_initial_parameters(cfg, recorded);
  load_initial_parameters(cfg, unrecorded);
  const rollout::Rollout& r = recorded.collect(0);
  unrecorded.begin();
  const auto* actions = r.field(field::kActions).as<uint8_t>();
  const auto* behaviour_logp = r.field(field::kBehaviourLogp).as<float>();
  for (int t = 0; t < kSteps; ++t) {
    unrecorded.step();
    for (int i = 0; i < kEnvs; ++i) {
      // step() writes its behaviour log-prob as step 0 of its own rollout.
      EXPECT_EQ(unrecorded.rollout().field(field::kBehaviourLogp).as<float>()[i], behaviour_logp[t * kEnvs + i])
          << "t " << t << " env " << i << " action " << int(actions[t * kEnvs + i]);
    }
  }
  for (int i = 0; i < 2 * kEnvs; ++i) EXPECT_EQ(unrecorded.envs().positions()[i], recorded.envs().positions()[i]);
}
