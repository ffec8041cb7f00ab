// The actors' Eigen forward of InfoBot against the LibTorch module it
// mirrors: same flat parameters, observations, noise and recurrent states.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <stdexcept>

#include "common/env/encoding.h"
#include "common/methods/infobot/infobot_forward.h"
#include "common/methods/infobot/infobot_net.h"
#include "common/models/flat_parameters.h"

using namespace irvic;

namespace {

torch::Tensor observations(const env::ObservationLayout& layout, int64_t n) {
  auto obs = torch::zeros({n, layout.size});
  obs.narrow(1, layout.image_offset, layout.image_size)
      .copy_((torch::rand({n, layout.image_size}) < 0.15).to(torch::kFloat32));
  const auto dir = torch::randint(0, env::kNumDirections, {n}, torch::kLong);
  obs.narrow(1, layout.direction_offset, env::kNumDirections).scatter_(1, dir.unsqueeze(1), 1.0);
  obs.narrow(1, layout.position_offset, 2).copy_(torch::randint(1, 25, {n, 2}).to(torch::kFloat32));
  obs.narrow(1, layout.goal_offset, 2).copy_(torch::rand({n, 2}) * 2 - 1);
  return obs;
}

float max_abs_difference(const torch::Tensor& a, const inference::Matrix& b) {
  const auto bt = torch::from_blob(const_cast<float*>(b.data()), {b.rows(), b.cols()});
  return (a - bt).abs().max().item<float>();
}

void expect_same_forward(int view, int hidden, int z_dim) {
  SCOPED_TRACE("view " + std::to_string(view) + ", hidden " + std::to_string(hidden) + ", z " + std::to_string(z_dim));
  torch::manual_seed(13);
  const env::ObservationLayout layout(view);
  models::InfoBotNet net(layout, hidden, z_dim);
  models::FlatParameters params(*net);
  {
    torch::NoGradGuard no_grad;
    params.values().add_(torch::randn_like(params.values()) * 0.1);
  }
  inference::InfoBotForward forward(layout, hidden, z_dim);
  forward.load(params.data(), params.size());

  const int64_t n = 11;
  torch::InferenceMode inference_mode;
  auto state = torch::zeros({n, hidden});
  inference::Matrix h = inference::Matrix::Zero(n, hidden), log_probs;
  for (int t = 0; t < 6; ++t) {
    const auto obs = observations(layout, n).contiguous();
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
