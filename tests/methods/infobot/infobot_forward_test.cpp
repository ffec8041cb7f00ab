// The actors' Eigen forward of InfoBot against the LibTorch module it
// mirrors: same flat parameters, observations, noise and recurrent states.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <stdexcept>

#include "common/env/encoding.h"
#include "common/methods/infobot/infobot_forward.h"
#include "common/methods/infobot/infobot_net.h"
#include "common/models/flat_parameters.h"
#include "tests/methods/forward_comparison.h"

using namespace irvic;

namespace {

using irvic::testing::max_abs_difference;
using irvic::testing::random_observations;

void expect_same_forward(int view, int hidden, int z_dim) {
  SCOPED_TRACE("view " + std::to_string(view) + ", hidden " + std::to_string(hidden) + ", z " + std::to_string(z_dim));
  torch::manual_seed(13);
  const env::ObservationLayout layout(view);
  models::InfoBotNet net(layout, hidden, z_dim);
  models::FlatParameters params(*net);
  irvic::testing::perturb(params);
  inference::InfoBotForward forward(layout, hidden, z_dim);
  forward.load(params.data(), params.size());

  const int64_t n = 11;
  torch::InferenceMode inference_mode;
  auto state = torch::zeros({n, hidden});
  inference::Matrix h = inference::Matrix::Zero(n, hidden), log_probs;
  for (int t = 0; t < 6; ++t) {
    const auto obs = random_observations(layout, n);
    const auto noise = torch::randn({n, z_dim}).contiguous();
    state = net->gru()->step(net->features(obs), state);
    const models::Gaussian g = net->encode(state, net->goal(obs));
    const auto expected = torch::log_softmax(net->logits(state, g.mu + g.sigma * noise), 1);
    forward.step(obs.data_ptr<float>(), n, h, noise.data_ptr<float>(), log_probs);
    EXPECT_LT(max_abs_difference(state, h), 1e-5f) << "GRU state, step " << t;
    EXPECT_LT(max_abs_difference(expected, log_probs), 1e-5f) << "log pi, step " << t;
  }
  EXPECT_GT(state.abs().max().item<float>(), 0.1f) << "a state far from 0, so the comparison means something";
}

}  // namespace

TEST(InfoBotForwardTest, EigenMatchesLibTorchOn3And7Views) {
  expect_same_forward(3, 128, 32);
  expect_same_forward(7, 32, 8);
}

TEST(InfoBotForwardTest, ParametersOfAnotherSizeAreRefused) {
  const env::ObservationLayout layout(3);
  models::InfoBotNet net(layout, 64, 16);
  models::FlatParameters params(*net);
  inference::InfoBotForward other_z(layout, 64, 8);
  EXPECT_THROW(other_z.load(params.data(), params.size()), std::invalid_argument);
  inference::InfoBotForward same(layout, 64, 16);
  EXPECT_NO_THROW(same.load(params.data(), params.size()));
}

TEST(InfoBotForwardTest, SignatureIsTheLibTorchModulesWithoutTorch) {
  for (const int view : {3, 7}) {
    const env::ObservationLayout layout(view);
    models::InfoBotNet net(layout, 32, 8);
    EXPECT_EQ(inference::InfoBotForward(layout, 32, 8).signature(), models::FlatParameters(*net).signature())
        << "view " << view;
  }
}
