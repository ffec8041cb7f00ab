// The learner recomputes exactly what the actor did: with the actor holding
// the learner's parameters, the learner's log-probs of the sampled actions
// equal the behaviour log-probs shipped in the rollout, across GRU state
// carried between rollouts and episodes ending inside them.
#include <gtest/gtest.h>

#include "actor/rollout_recorder.h"
#include "common/config/run_config.h"
#include "common/methods/goal_a2c.h"
#include "learner/batcher.h"

using namespace irvic;

TEST(RecomputeTest, LearnerLogProbsMatchTheActorsBehaviourLogProbs) {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 7 } a2c { batch_envs: 8 rollout_steps: 5 }", "test");
  config::validate(cfg);
  methods::GoalLearner learner(cfg);
  methods::GoalActorPolicy policy(cfg, 8, 5);

  env::VectorEnvOptions vo;
  vo.spec = config::env_spec(cfg);
  vo.num_envs = 8;
  vo.layouts = config::layout_choice(cfg);
  vo.seed = 3;
  env::VectorEnv envs(vo);
  envs.reset_all();
  auto specs = rollout::common_fields(3);
  for (auto& f : policy.extra_fields()) specs.push_back(f);
  rollout::Rollout r(specs, 5, 8);
  actor::RolloutRecorder recorder(envs, r);
  learner::Batcher batcher(specs, 5, 3);

  int episodes = 0;
  for (uint64_t version = 0; version < 6; ++version) {
    policy.set_parameters({version, learner.parameters(), learner.parameter_count(), {}});
    actor::collect_rollout(envs, policy, recorder, r, version);
    episodes += static_cast<int>(r.episodes.size());
    learner::QueuedRollout q;
    q.message = std::make_unique<proto::Envelope>();
    wire::encode_rollout(r, q.message->mutable_rollout());
    q.view = wire::validate_rollout(q.message->rollout(), specs, 5, 8);
    q.num_envs = 8;
    const methods::Metrics m = learner.update(batcher.assemble({&q}));
    double gap = -1;
    for (const auto& [k, v] : m) {
      if (k == "logp_gap") gap = v;
    }
    EXPECT_GE(gap, 0.0);
    EXPECT_LT(gap, 1e-5) << "version " << version;
  }
  EXPECT_GE(episodes, 8) << "episodes must end inside rollouts for this test to mean something";
}
