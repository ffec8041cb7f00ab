// The options learner trains its decoders (q and DISDAIN's ensemble) on a
// thread of its own beside the policy's backward: two learners fed the same
// batches must stay bit-identical, with the decoders' gradients applied.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "common/config/run_config.h"
#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;
using irvic::testing::metric;

namespace {

void expect_twins_stay_identical(const std::string& options) {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } method { options { hidden: 16 z_dim: 4 " +
          options + " } }",
      "test");
  config::validate(cfg);
  auto a = methods::make_learner_method(cfg);
  auto b = methods::make_learner_method(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  for (uint64_t v = 0; v < 15; ++v) {
    rollouts.policy().set_parameters({v, a->parameters(), a->parameter_count(), a->actor_state()});
    const methods::Batch& batch = rollouts.next(v);
    const auto ma = a->update(batch);
    const auto mb = b->update(batch);
    for (const char* name : {"inference_loss", "grad_norm_inference", "empowerment", "policy_loss"}) {
      ASSERT_EQ(metric(ma, name), metric(mb, name)) << name << " at update " << v;
    }
    ASSERT_EQ(std::memcmp(a->parameters(), b->parameters(), sizeof(float) * static_cast<size_t>(a->parameter_count())),
              0)
        << "parameters at update " << v;
    EXPECT_GT(metric(ma, "grad_norm_inference"), 0.0) << "q's backward ran";
  }
}

}  // namespace

TEST(DecoderThreadTest, IrvicWithTheEnsembleBonusGivesTwinLearnersTheSameUpdates) {
  expect_twins_stay_identical("beta: 1e-3 disagreement_bonus: 1 disagreement_members: 3");
}

TEST(DecoderThreadTest, DiaynGivesTwinLearnersTheSameUpdates) { expect_twins_stay_identical("objective: DIAYN"); }
