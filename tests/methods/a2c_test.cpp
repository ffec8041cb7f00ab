#include <gtest/gtest.h>

#include "common/methods/a2c.h"

using namespace irvic::methods;

TEST(A2CTest, GaeMatchesHandComputedValuesAndStopsAtEpisodeEnds) {
  // Column 0 by hand (gamma 0.9, lambda 0.8), done after step 1:
  //   d0 = 1 + 0.9*0.2 - 0.5 = 0.68, d1 = 0 - 0.2 = -0.2 (no bootstrap), d2 = 2 + 0.9*0.3 - 0.1 = 2.17
  //   A2 = 2.17, A1 = -0.2 (the trace stops), A0 = 0.68 + 0.72 * -0.2 = 0.536
  const auto rewards = torch::tensor({{1.0f, 0.0f}, {0.0f, 0.0f}, {2.0f, 0.0f}});
  const auto values = torch::tensor({{0.5f, 0.0f}, {0.2f, 0.0f}, {0.1f, 0.0f}, {0.3f, 0.0f}});
  const auto dones = torch::tensor({{0.0f, 0.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}});
  const auto adv = gae(rewards, values, dones, 0.9, 0.8);
  EXPECT_NEAR(adv[0][0].item<float>(), 0.536f, 1e-6);
  EXPECT_NEAR(adv[1][0].item<float>(), -0.2f, 1e-6);
  EXPECT_NEAR(adv[2][0].item<float>(), 2.17f, 1e-6);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(adv[t][1].item<float>(), 0.0f);
}

TEST(A2CTest, GaeWithLambdaOneIsTheDiscountedReturnMinusValue) {
  const auto rewards = torch::tensor({{1.0f}, {1.0f}, {1.0f}});
  const auto values = torch::tensor({{0.0f}, {0.0f}, {0.0f}, {10.0f}});
  const auto dones = torch::zeros({3, 1});
  const auto adv = gae(rewards, values, dones, 0.5, 1.0);
  // 1 + 0.5 + 0.25 + 0.125 * 10
  EXPECT_NEAR(adv[0][0].item<float>(), 3.0f, 1e-6);
}

TEST(A2CTest, AdvantagesAreNormalizedAtEachTimeStepAcrossTheBatch) {
  const auto x = torch::tensor({{1.0f, 3.0f}, {2.0f, 2.0f}});
  const auto n = normalize_per_step(x);
  EXPECT_NEAR(n[0][0].item<float>(), -1.0f, 1e-6);
  EXPECT_NEAR(n[0][1].item<float>(), 1.0f, 1e-6);
  EXPECT_NEAR(n[1][0].item<float>(), 0.0f, 1e-6);
  EXPECT_NEAR(n[1][1].item<float>(), 0.0f, 1e-6);
}

TEST(A2CTest, ImportanceWeightsAreTruncatedAndOffWhenClipIsZero) {
  const auto logp = torch::tensor({-1.0f, -2.0f});
  const auto behaviour = torch::tensor({-1.5f, -1.0f});
  const auto w = truncated_importance_weights(logp, behaviour, 1.0);
  EXPECT_NEAR(w[0].item<float>(), 1.0f, 1e-6);
  EXPECT_NEAR(w[1].item<float>(), std::exp(-1.0f), 1e-6);
  const auto off = truncated_importance_weights(logp, behaviour, 0.0);
  EXPECT_EQ(off[1].item<float>(), 1.0f);
}

TEST(A2CTest, ALossMaskDropsMaskedStepsFromBothTermsAndKeepsTheMeanOverAllSteps) {
  irvic::proto::A2CConfig a2c;
  a2c.set_normalize_advantages(false);
  const auto shaped = torch::tensor({{1.0f, 2.0f}, {0.5f, -1.0f}});
  const auto values = torch::tensor({{0.1f, 0.2f}, {0.3f, 0.4f}, {0.0f, 0.5f}}).requires_grad_(true);
  const auto dones = torch::zeros({2, 2});
  const auto logp = torch::tensor({{-1.0f, -2.0f}, {-0.5f, -1.5f}}).requires_grad_(true);
  const auto behaviour = logp.detach();
  const auto full = actor_critic_loss(shaped, values, dones, logp, behaviour, a2c);
  const auto ones = actor_critic_loss(shaped, values, dones, logp, behaviour, a2c, torch::ones({2, 2}));
  EXPECT_NEAR(ones.policy_loss.item<float>(), full.policy_loss.item<float>(), 1e-6);
  EXPECT_NEAR(ones.value_loss.item<float>(), full.value_loss.item<float>(), 1e-6);
  // Only step 1 of env 0 kept: its terms over all four steps.
  const auto mask = torch::tensor({{0.0f, 0.0f}, {1.0f, 0.0f}});
  const auto one = actor_critic_loss(shaped, values, dones, logp, behaviour, a2c, mask);
  const auto adv = gae(shaped, values.detach(), dones, a2c.gamma(), a2c.gae_lambda());
  EXPECT_NEAR(one.policy_loss.item<float>(), -(adv[1][0] * logp[1][0]).item<float>() / 4, 1e-6);
  EXPECT_NEAR(one.value_loss.item<float>(), adv[1][0].pow(2).item<float>() / 4, 1e-6);
}

// One bad batch must not destroy a run: a non-finite loss leaves the
// parameters and RMSprop's state as they were, a finite one is applied.
TEST(A2CTest, ApplyLossSkipsAStepWhoseLossIsNotFinite) {
  torch::nn::Linear net(3, 2);
  irvic::models::FlatParameters params(*net);
  irvic::models::FlatRmsProp optimizer(params, 1e-2, 0.99, 1e-5);
  const auto x = torch::ones({4, 3});
  const auto before = params.values().clone();
  const auto square_before = optimizer.square_avg().clone();

  const float skipped = apply_loss(net(x).sum() * std::numeric_limits<float>::infinity(), params, optimizer, 0.5f);
  EXPECT_FALSE(std::isfinite(skipped));
  EXPECT_TRUE(torch::equal(params.values(), before)) << "the parameters were changed by a non-finite step";
  EXPECT_TRUE(torch::equal(optimizer.square_avg(), square_before));

  const float applied = apply_loss(net(x).sum(), params, optimizer, 0.5f);
  EXPECT_TRUE(std::isfinite(applied));
  EXPECT_FALSE(torch::equal(params.values(), before));
}

TEST(A2CTest, VTraceOnPolicyGivesTheGaeReturns) {
  torch::manual_seed(3);
  const auto rewards = torch::randn({6, 4});
  const auto values = torch::randn({7, 4});
  const auto dones = (torch::rand({6, 4}) < 0.2).to(torch::kFloat32);
  const auto v = vtrace(rewards, values, dones, torch::zeros({6, 4}), 0.99, 0.95, 1.0, 1.0);
  const auto gae_returns = gae(rewards, values, dones, 0.99, 0.95) + values.narrow(0, 0, 6);
  EXPECT_TRUE(torch::allclose(v.vs, gae_returns, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(v.rhos, torch::ones({6, 4})));
  // With lambda 1 the policy advantage is GAE(1)'s.
  const auto one = vtrace(rewards, values, dones, torch::zeros({6, 4}), 0.99, 1.0, 1.0, 1.0);
  EXPECT_TRUE(torch::allclose(one.policy_advantages, gae(rewards, values, dones, 0.99, 1.0), 1e-5, 1e-6));
}

TEST(A2CTest, VTraceTruncatesRatiosAndAnEpisodeEndCutsTheTrace) {
  // T = 2, one env, gamma 0.9, lambda 1, pi/mu = (2, 0.5), rho-bar = c-bar = 1:
  // rho = c = (1, 0.5). By hand: delta_1 = 0.5 (2 + 0.9 * 1 - 0.25) = 1.325,
  // v_1 = 0.25 + 1.325; v_0 = 0.5 + (1 + 0.9 * 0.25 - 0.5) + 0.9 * 1 * 1.325.
  const auto rewards = torch::tensor({1.0f, 2.0f}).view({2, 1});
  const auto values = torch::tensor({0.5f, 0.25f, 1.0f}).view({3, 1});
  const auto log_ratio = torch::log(torch::tensor({2.0f, 0.5f})).view({2, 1});
  const auto v = vtrace(rewards, values, torch::zeros({2, 1}), log_ratio, 0.9, 1.0, 1.0, 1.0);
  EXPECT_NEAR(v.rhos[0][0].item<float>(), 1.0f, 1e-6);
  EXPECT_NEAR(v.rhos[1][0].item<float>(), 0.5f, 1e-6);
  EXPECT_NEAR(v.vs[1][0].item<float>(), 1.575f, 1e-5);
  EXPECT_NEAR(v.vs[0][0].item<float>(), 2.4175f, 1e-5);
  EXPECT_NEAR(v.policy_advantages[0][0].item<float>(), 1.0f + 0.9f * 1.575f - 0.5f, 1e-5);
  EXPECT_NEAR(v.policy_advantages[1][0].item<float>(), 2.0f + 0.9f * 1.0f - 0.25f, 1e-5);
  // Step 0 ends its episode: nothing of step 1 reaches it.
  const auto cut = vtrace(rewards, values, torch::tensor({1.0f, 0.0f}).view({2, 1}), log_ratio, 0.9, 1.0, 1.0, 1.0);
  EXPECT_NEAR(cut.vs[0][0].item<float>(), 1.0f, 1e-6);
  EXPECT_NEAR(cut.policy_advantages[0][0].item<float>(), 0.5f, 1e-6);
}
