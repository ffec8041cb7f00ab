// The actors' Eigen forward of the option agent against the LibTorch module it
// mirrors: same flat parameters, observations, options, noise and states.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <stdexcept>

#include "common/env/encoding.h"
#include "common/methods/options/option_agent_forward.h"
#include "common/methods/options/option_nets.h"
#include "common/models/flat_parameters.h"
#include "tests/methods/forward_comparison.h"

using namespace irvic;

namespace {

using irvic::testing::max_abs_difference;
using irvic::testing::random_observations;

void expect_same_forward(int view, int hidden, int z_dim, int max_options) {
  SCOPED_TRACE("view " + std::to_string(view) + ", hidden " + std::to_string(hidden) + ", z " + std::to_string(z_dim));
  torch::manual_seed(11);
  const env::ObservationLayout layout(view);
  models::OptionAgent agent(layout, hidden, z_dim, max_options, 1.0);
  models::FlatParameters params(*agent);
  irvic::testing::perturb(params);
  inference::OptionAgentForward forward(layout, hidden, z_dim, max_options);
  forward.load(params.data(), params.size());

  const int64_t n = 13;
  torch::InferenceMode inference_mode;
  const auto options = torch::one_hot(torch::randint(0, max_options, {n}, torch::kLong), max_options)
                           .to(torch::kFloat32)
                           .contiguous();
  const inference::Matrix options_matrix = inference::ConstMatrixMap(options.data_ptr<float>(), n, max_options);
  auto state = torch::zeros({n, hidden});
  inference::Matrix h = inference::Matrix::Zero(n, hidden), log_probs;
  for (int t = 0; t < 6; ++t) {
    // Odd steps see 3 distinct observations over the 13 envs, as the trunk's
    // deduplication does on a small world; even steps 13 distinct ones.
    const auto obs = t % 2 ? random_observations(layout, 3).index_select(0, torch::arange(n) % 3).contiguous()
                           : random_observations(layout, n);
    const auto noise = torch::randn({n, z_dim}).contiguous();
    auto& encoder = agent->encoder;
    state = encoder->gru()->step(encoder->inputs(obs, options), state);
    const models::Gaussian g = encoder->head(state);
    const auto z = g.mu + g.sigma * noise;
    const auto expected = torch::log_softmax(agent->policy->logits(agent->policy->features(obs), z), 1);
    forward.step(obs.data_ptr<float>(), n, options_matrix, h, noise.data_ptr<float>(), log_probs);
    EXPECT_LT(max_abs_difference(state, h), 1e-5f) << "encoder state, step " << t;
    EXPECT_LT(max_abs_difference(expected, log_probs), 1e-5f) << "log pi, step " << t;
  }
  EXPECT_GT(state.abs().max().item<float>(), 0.1f) << "a state far from 0, so the comparison means something";
}

}  // namespace

TEST(OptionAgentForwardTest, EigenMatchesLibTorchOn3And7Views) {
  expect_same_forward(3, 64, 16, 32);
  expect_same_forward(7, 32, 8, 12);
}

TEST(OptionAgentForwardTest, ParametersOfAnotherSizeAreRefused) {
  const env::ObservationLayout layout(3);
  models::OptionAgent agent(layout, 64, 16, 32);
  models::FlatParameters params(*agent);
  inference::OptionAgentForward other_z(layout, 64, 8, 32);
  EXPECT_THROW(other_z.load(params.data(), params.size()), std::invalid_argument);
  inference::OptionAgentForward same(layout, 64, 16, 32);
  EXPECT_NO_THROW(same.load(params.data(), params.size()));
}

TEST(OptionAgentForwardTest, SignatureIsTheLibTorchModulesWithoutTorch) {
  for (const int view : {3, 7}) {
    const env::ObservationLayout layout(view);
    models::OptionAgent agent(layout, 32, 8, 12);
    EXPECT_EQ(inference::OptionAgentForward(layout, 32, 8, 12).signature(), models::FlatParameters(*agent).signature())
        << "view " << view;
  }
}
