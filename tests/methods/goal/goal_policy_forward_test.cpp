// The actors' Eigen forward of the goal policy against the LibTorch module it
// mirrors: same flat parameters, same observations, same recurrent states.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <stdexcept>

#include "common/env/encoding.h"
#include "common/methods/goal/goal_policy_forward.h"
#include "common/methods/goal/goal_policy_net.h"
#include "common/models/flat_parameters.h"
#include "tests/methods/forward_comparison.h"

using namespace irvic;

namespace {

using irvic::testing::max_abs_difference;
using irvic::testing::random_observations;

void expect_same_forward(int view, int hidden, models::GoalPolicyInput input) {
  SCOPED_TRACE("view " + std::to_string(view) + ", hidden " + std::to_string(hidden) +
               (input == models::GoalPolicyInput::Flat ? ", flat" : ", conv trunk"));
  torch::manual_seed(7);
  const env::ObservationLayout layout(view);
  models::GoalPolicyNet net(layout, hidden, input);
  models::FlatParameters params(*net);
  irvic::testing::perturb(params);
  inference::GoalPolicyForward forward(layout, hidden, input == models::GoalPolicyInput::ConvTrunk);
  forward.load(params.data(), params.size());

  const int64_t n = 17;
  torch::InferenceMode inference_mode;
  auto state = torch::zeros({n, hidden});
  inference::Matrix h = inference::Matrix::Zero(n, hidden), log_probs;
  for (int t = 0; t < 6; ++t) {
    const auto obs = random_observations(layout, n);
    state = net->gru()->step(net->features(obs), state);
    const auto expected = torch::log_softmax(net->logits(state), 1);
    forward.step(obs.data_ptr<float>(), n, h, log_probs);
    ASSERT_EQ(log_probs.cols(), env::kNumActions);
    EXPECT_LT(max_abs_difference(state, h), 1e-5f) << "GRU state, step " << t;
    EXPECT_LT(max_abs_difference(expected, log_probs), 1e-5f) << "log pi, step " << t;
  }
  EXPECT_GT(state.abs().max().item<float>(), 0.1f) << "a state far from 0, so the comparison means something";
}

}  // namespace

TEST(GoalPolicyForwardTest, EigenMatchesLibTorchWithTheConvTrunkOn3And7Views) {
  expect_same_forward(3, 128, models::GoalPolicyInput::ConvTrunk);
  expect_same_forward(7, 64, models::GoalPolicyInput::ConvTrunk);
}

TEST(GoalPolicyForwardTest, EigenMatchesLibTorchWithTheFlatInput) {
  expect_same_forward(3, 128, models::GoalPolicyInput::Flat);
  expect_same_forward(7, 32, models::GoalPolicyInput::Flat);
}

TEST(GoalPolicyForwardTest, ParametersOfAnotherSizeAreRefused) {
  const env::ObservationLayout layout(3);
  models::GoalPolicyNet net(layout, 64);
  models::FlatParameters params(*net);
  inference::GoalPolicyForward other_hidden(layout, 128, true);
  EXPECT_THROW(other_hidden.load(params.data(), params.size()), std::invalid_argument);
  inference::GoalPolicyForward flat(layout, 64, false);
  EXPECT_THROW(flat.load(params.data(), params.size()), std::invalid_argument);
  inference::GoalPolicyForward same(layout, 64, true);
  EXPECT_NO_THROW(same.load(params.data(), params.size()));
  EXPECT_THROW(same.load(params.data(), params.size() - 1), std::invalid_argument);
}

TEST(GoalPolicyForwardTest, SignatureIsTheLibTorchModulesWithoutTorch) {
  for (const int view : {3, 7}) {
    for (const auto input : {models::GoalPolicyInput::ConvTrunk, models::GoalPolicyInput::Flat}) {
      const env::ObservationLayout layout(view);
      models::GoalPolicyNet net(layout, 64, input);
      const inference::GoalPolicyForward forward(layout, 64, input == models::GoalPolicyInput::ConvTrunk);
      EXPECT_EQ(forward.signature(), models::FlatParameters(*net).signature()) << "view " << view;
    }
  }
}
