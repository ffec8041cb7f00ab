#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "common/methods/a2c.h"
#include "common/methods/options/option_nets.h"

using namespace irvic;
using namespace irvic::models;

TEST(OptionNetsTest, VicRewardIsLogQMinusLogPriorOverTheFirstKSlots) {
  // Four active slots with equal logits: q = 1/4 each, whatever the fifth holds.
  const auto logits = torch::tensor({{0.0f, 0.0f, 0.0f, 0.0f, 9.0f}});
  const auto log_q = masked_log_softmax(logits, 4);
  EXPECT_NEAR(log_q[0][0].item<float>() + std::log(4.0f), 0.0f, 1e-6) << "a uniform q carries no empowerment";
  EXPECT_TRUE(std::isinf(log_q[0][4].item<float>()));
  // A confident decoder: q(omega) = 1 - tiny gives log K nats.
  const auto sure = masked_log_softmax(torch::tensor({{20.0f, 0.0f, 0.0f, 0.0f}}), 4);
  EXPECT_NEAR(sure[0][0].item<float>() + std::log(4.0f), std::log(4.0f), 1e-5);
}

TEST(OptionNetsTest, GaeWithTheEpisodicVicTermAddsItUndiscountedToEveryStep) {
  // Two steps, the episode ends after the second; per-step rewards 0.1, 0.2,
  // values 0.5, 0.4; gamma 0.9, lambda 1; R_vic = 1.5 at the end.
  const auto rewards = torch::tensor({{0.1f}, {0.2f}});
  const auto values = torch::tensor({{0.5f}, {0.4f}, {0.0f}});
  const auto dones = torch::tensor({{0.0f}, {1.0f}});
  const auto adv = methods::gae(rewards, values, dones, 0.9, 1.0) + torch::tensor({1.5f}).unsqueeze(0);
  // A1 = 0.2 - 0.4 + 1.5; A0 = 0.1 + 0.9 * 0.2 - 0.5 + 1.5
  EXPECT_NEAR(adv[1][0].item<float>(), 1.3f, 1e-6);
  EXPECT_NEAR(adv[0][0].item<float>(), 1.28f, 1e-6);
}

// The reactive policy never sees the option: with z fixed, changing omega
// leaves the action distribution unchanged, and omega's only path to the
// actions is through z.
TEST(OptionNetsTest, ReactivePolicyGetsNoOptionInput) {
  torch::manual_seed(4);
  const env::ObservationLayout layout(3);
  OptionAgent agent(layout, 32, 8, 4);
  const auto obs = torch::rand({2, layout.size});
  auto one_hot = torch::zeros({2, 4});
  one_hot.select(1, 0).fill_(1.0f);
  one_hot.set_requires_grad(true);
  auto& enc = agent->encoder;
  const auto h = enc->gru()->step(enc->inputs(obs, one_hot), torch::zeros({2, 32}));
  const auto z = enc->head(h).mu;
  const auto features = agent->policy->features(obs);

  const auto fixed = z.detach();
  const auto logits = agent->policy->logits(features, fixed);
  auto other = torch::zeros({2, 4});
  other.select(1, 3).fill_(1.0f);
  const auto h_other = enc->gru()->step(enc->inputs(obs, other), torch::zeros({2, 32}));
  EXPECT_FALSE(torch::allclose(enc->head(h_other).mu, z)) << "the options differ in z";
  EXPECT_TRUE(torch::equal(agent->policy->logits(features, fixed), logits)) << "same z, same actions";

  logits.sum().backward({}, /*retain_graph=*/true);
  EXPECT_FALSE(one_hot.grad().defined()) << "no path from omega to the actions with z fixed";
  agent->policy->logits(features, z).sum().backward();
  ASSERT_TRUE(one_hot.grad().defined());
  EXPECT_GT(one_hot.grad().abs().sum().item<float>(), 0.0f) << "through z the option does reach the actions";
}

TEST(OptionNetsTest, InferenceNetworkShapes) {
  OptionInference pair(2, 16, 32), single(1, 16, 32);
  EXPECT_EQ(pair->logits({torch::zeros({5, 2}), torch::ones({5, 2})}).sizes(), (std::vector<int64_t>{5, 32}));
  EXPECT_EQ(single->logits({torch::zeros({5, 2})}).sizes(), (std::vector<int64_t>{5, 32}));
}
