// DISDAIN's decoder ensemble: the disagreement formula, its training, and
// that the options learner with the bonus starts from the same networks as
// without it and reports the bonus.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/methods/options/decoder_ensemble.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;
using irvic::testing::metric;

TEST(DecoderEnsembleTest, DisagreementIsZeroWhenMembersAgreeAndLogMWhenEachIsSureOfAnOption) {
  const float inf = std::numeric_limits<float>::infinity();
  // [M = 2, B = 2, K = 3], slot 2 masked: episode 0 both members say
  // (0.3, 0.7); episode 1 member 0 is sure of option 0, member 1 of option 1.
  const auto agree = torch::tensor({0.3f, 0.7f}).log();
  const auto log_q = torch::stack({torch::stack({torch::cat({agree, torch::tensor({-inf})}),
                                                 torch::tensor({0.0f, -inf, -inf})}),
                                   torch::stack({torch::cat({agree, torch::tensor({-inf})}),
                                                 torch::tensor({-inf, 0.0f, -inf})})});
  const auto d = methods::ensemble_disagreement(log_q);
  ASSERT_EQ(d.sizes(), (std::vector<int64_t>{2}));
  EXPECT_NEAR(d[0].item<float>(), 0.0f, 1e-6f);
  EXPECT_NEAR(d[1].item<float>(), std::log(2.0f), 1e-6f);
}

TEST(DecoderEnsembleTest, TrainingOnEpisodesMakesTheMembersAgreeThere) {
  torch::manual_seed(3);
  methods::DecoderEnsemble ensemble(4, 32, 4, 3e-3, 1e-8);
  // Four options ending in four corners of a unit square, from the centre.
  const auto start = torch::full({4, 2}, 0.5f);
  const auto final_position = torch::tensor({0.1f, 0.1f, 0.9f, 0.1f, 0.1f, 0.9f, 0.9f, 0.9f}).view({4, 2});
  const auto options = torch::arange(4, torch::kLong);
  const float before = ensemble.loss(ensemble.log_q(start, final_position, 4), options).item<float>();
  for (int step = 0; step < 300; ++step) {
    ensemble.zero_grad();
    ensemble.loss(ensemble.log_q(start, final_position, 4), options).backward();
    ensemble.step();
  }
  const auto log_q = ensemble.log_q(start, final_position, 4).detach();
  EXPECT_LT(ensemble.loss(log_q, options).item<float>(), 0.1f * before);
  EXPECT_LT(methods::ensemble_disagreement(log_q).max().item<float>(), 0.05f);
}

TEST(DecoderEnsembleTest, OptionLearnerWithTheBonusStartsFromTheSameNetworksAndReportsIt) {
  const std::string base =
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } method { options { hidden: 16 z_dim: 4 ";
  auto without_cfg = config::parse_run_config(base + "} }", "test");
  auto with_cfg = config::parse_run_config(base + "disagreement_bonus: 1 disagreement_members: 3 } }", "test");
  config::validate(with_cfg);
  auto without = methods::make_learner_method(without_cfg);
  auto with = methods::make_learner_method(with_cfg);
  ASSERT_EQ(without->parameter_count(), with->parameter_count());
  EXPECT_EQ(std::memcmp(without->parameters(), with->parameters(),
                        sizeof(float) * static_cast<size_t>(with->parameter_count())),
            0)
      << "the ensemble is built after the agent, from later draws";

  irvic::testing::GoalRollouts rollouts(with_cfg, 5);
  rollouts.policy().set_parameters({0, with->parameters(), with->parameter_count(), with->actor_state()});
  const methods::Batch& batch = rollouts.next(0);
  const auto m_with = with->update(batch);
  const auto m_without = without->update(batch);
  const double d = metric(m_with, "disagreement");
  EXPECT_GT(d, 0.0) << "fresh decoders disagree";
  EXPECT_LE(d, std::log(3.0));
  EXPECT_GT(metric(m_with, "ensemble_loss"), 0.0);
  EXPECT_NE(std::memcmp(without->parameters(), with->parameters(),
                        sizeof(float) * static_cast<size_t>(with->parameter_count())),
            0)
      << "the bonus reaches the policy's update";
}

TEST(DecoderEnsembleTest, TheBonusIsRejectedForDiayn) {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false layouts { fixed: true } } "
      "a2c { batch_envs: 8 rollout_steps: 5 } method { options { objective: DIAYN disagreement_bonus: 1 } }",
      "test");
  try {
    config::validate(cfg);
    FAIL() << "DIAYN with the disagreement bonus validated";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("disagreement_bonus"), std::string::npos) << e.what();
  }
}
