// InfoBot: its beta schedule, and the transfer bonus of a frozen InfoBot whose
// recurrent state runs over each episode and restarts with the next, in Eigen
// against the LibTorch module.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/methods/infobot/infobot.h"
#include "common/methods/infobot/infobot_bonus.h"
#include "common/methods/infobot/infobot_forward.h"
#include "common/models/option_measures.h"
#include "tests/methods/forward_comparison.h"

using namespace irvic;

namespace {

bonus::FrozenModel infobot_model(bool zero_weights) {
  bonus::FrozenModel m;
  auto* c = m.source.mutable_method()->mutable_infobot();
  c->set_hidden(8);
  c->set_z_dim(3);
  m.source.mutable_env()->set_name("MultiRoom-N2-S4-V3");
  torch::manual_seed(4);
  models::InfoBotNet net(env::ObservationLayout(3), 8, 3);
  if (zero_weights) {
    torch::NoGradGuard no_grad;
    for (auto& p : net->named_parameters()) {
      p.value().zero_();
      if (p.key() == "mu.bias") p.value().fill_(0.5f);
    }
  }
  models::FlatParameters flat(*net);
  m.signature = "infobot:" + flat.signature();
  m.parameters.assign(flat.data(), flat.data() + flat.size());
  return m;
}

// net's weights perturbed in place (hidden 16, z 4), as a frozen model for a view x view run.
bonus::FrozenModel perturbed_model(models::InfoBotNet& net, int view) {
  models::FlatParameters flat(*net);
  irvic::testing::perturb(flat);
  bonus::FrozenModel frozen;
  auto* c = frozen.source.mutable_method()->mutable_infobot();
  c->set_hidden(16);
  c->set_z_dim(4);
  frozen.source.mutable_env()->set_view_size(view);
  frozen.signature = "infobot:" + flat.signature();
  frozen.parameters.assign(flat.data(), flat.data() + flat.size());
  return frozen;
}

std::vector<float> observations(int n, int salt) {
  std::vector<float> obs(static_cast<size_t>(n) * env::ObservationLayout(3).size);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = static_cast<float>((i * 5 + salt) % 4 == 0);
  return obs;
}

}  // namespace

TEST(InfoBotSchedule, BetaIsOffThenRampsLinearlyInEnvSteps) {
  proto::InfoBotConfig c;
  c.set_beta_delay_env_steps(1000);
  c.set_beta_ramp_env_steps(500);
  EXPECT_EQ(methods::infobot_beta_weight(c, 0), 0.0);
  EXPECT_EQ(methods::infobot_beta_weight(c, 999), 0.0);
  EXPECT_DOUBLE_EQ(methods::infobot_beta_weight(c, 1250), 0.5);
  EXPECT_EQ(methods::infobot_beta_weight(c, 5000), 1.0);
}

TEST(InfoBotBonus, IsTheKlOfTheGoalBottleneck) {
  // All weights 0 but mu's bias: z ~ N(0.5, softplus(0)^2) in every state.
  bonus::InfoBotBonus b(infobot_model(true), env::ObservationLayout(3));
  const auto obs = observations(2, 0);
  const std::vector<uint8_t> all{1, 1};
  b.start_episodes(obs.data(), all.data(), 2);
  std::vector<float> out(2);
  b.compute(obs.data(), 2, out.data());
  const double sigma = std::log(2.0) + 1e-6;
  const double expected = 3 * 0.5 * (0.25 + sigma * sigma - 1.0 - std::log(sigma * sigma));
  EXPECT_NEAR(out[0], expected, 1e-5);
  EXPECT_NEAR(out[1], expected, 1e-5);
}

TEST(InfoBotBonus, RecurrentStateRestartsWithEachEpisode) {
  const auto frozen = infobot_model(false);
  const auto first = observations(2, 1), second = observations(2, 2);
  const std::vector<uint8_t> all{1, 1}, only_env_1{0, 1};
  std::vector<float> used(2), fresh(2);

  bonus::InfoBotBonus a(frozen, env::ObservationLayout(3));
  a.start_episodes(first.data(), all.data(), 2);
  a.compute(second.data(), 2, used.data());
  a.start_episodes(first.data(), only_env_1.data(), 2);  // env 1's next episode starts at `first`
  a.compute(second.data(), 2, used.data());

  bonus::InfoBotBonus b(frozen, env::ObservationLayout(3));
  b.start_episodes(first.data(), all.data(), 2);
  b.compute(second.data(), 2, fresh.data());
  EXPECT_FLOAT_EQ(used[1], fresh[1]) << "env 1 forgot its previous episode";
  EXPECT_NE(used[0], fresh[0]) << "env 0 carries its history on";
}

TEST(InfoBotBonus, EigenMatchesTheLibTorchModuleOverEpisodes) {
  for (const int view : {3, 7}) {
    SCOPED_TRACE("view " + std::to_string(view));
    const env::ObservationLayout layout(view);
    torch::manual_seed(6);
    models::InfoBotNet net(layout, 16, 4);
    const bonus::FrozenModel frozen = perturbed_model(net, view);
    bonus::InfoBotBonus b(frozen, layout);

    torch::InferenceMode inference;
    const int n = 5;
    const auto kl = [&](const torch::Tensor& h, const torch::Tensor& x) {
      return models::kl_to_standard_normal(net->encode(h, net->goal(x)));
    };
    auto x = irvic::testing::random_observations(layout, n);
    const std::vector<uint8_t> all(n, 1);
    b.start_episodes(x.data_ptr<float>(), all.data(), n);
    auto h = net->gru()->step(net->features(x), torch::zeros({n, 16}));
    std::vector<float> out(n);
    for (int t = 0; t < 4; ++t) {
      x = irvic::testing::random_observations(layout, n);
      if (t == 2) {
        // Envs 1 and 3 end their episodes at x and start the next at a fresh observation.
        const std::vector<int> ending{1, 3};
        const auto rows = torch::tensor({1, 3}, torch::kLong);
        const auto final_obs = x.index_select(0, rows).contiguous();
        std::vector<float> final_out(2);
        b.score_final(final_obs.data_ptr<float>(), ending.data(), 2, final_out.data());
        const auto expected_final =
            kl(net->gru()->step(net->features(final_obs), h.index_select(0, rows)), final_obs);
        for (int r = 0; r < 2; ++r) EXPECT_NEAR(final_out[r], expected_final[r].item<float>(), 1e-5f) << "final " << r;
        const std::vector<uint8_t> restarting{0, 1, 0, 1, 0};
        b.start_episodes(x.data_ptr<float>(), restarting.data(), n);
        const auto started = net->gru()->step(net->features(x.index_select(0, rows)), torch::zeros({2, 16}));
        h.index_copy_(0, rows, started);
        x = irvic::testing::random_observations(layout, n);
      }
      b.compute(x.data_ptr<float>(), n, out.data());
      h = net->gru()->step(net->features(x), h);
      const auto expected = kl(h, x);
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(out[i], expected[i].item<float>(), 1e-5f * std::max(1.0f, expected[i].item<float>()))
            << "step " << t << ", env " << i;
      }
    }
    EXPECT_GT(h.abs().max().item<float>(), 0.1f) << "a state far from 0, so the comparison means something";
  }
}

TEST(InfoBotBonus, KeepsTheInputGatesPerViewAndDirectionWithTheForwardsValues) {
  // The same views and directions at other positions and with other goals:
  // the gates come from the cache, the values are the uncached forward's.
  const env::ObservationLayout layout(3);
  torch::manual_seed(8);
  models::InfoBotNet net(layout, 16, 4);
  const bonus::FrozenModel frozen = perturbed_model(net, 3);
  bonus::InfoBotBonus memoized(frozen, layout);
  inference::InfoBotForward direct(layout, 16, 4);
  direct.load(frozen.parameters.data(), static_cast<int64_t>(frozen.parameters.size()));

  const int n = 5;
  const auto x_tensor = irvic::testing::random_observations(layout, n);
  std::vector<float> x(x_tensor.data_ptr<float>(), x_tensor.data_ptr<float>() + n * layout.size);
  std::vector<float> y = x;  // elsewhere, towards another goal
  for (int i = 0; i < n; ++i) {
    for (int k = layout.position_offset; k < layout.size; ++k) y[i * layout.size + k] += 0.25f * (i + 1);
  }
  const std::vector<uint8_t> all(n, 1);
  memoized.start_episodes(x.data(), all.data(), n);
  inference::Matrix h = inference::Matrix::Zero(n, 16), mu, sigma;
  direct.advance(x.data(), n, h);
  for (const std::vector<float>* obs : {&y, &x, &y}) {
    std::vector<float> got(n), expected(n);
    memoized.compute(obs->data(), n, got.data());
    direct.advance(obs->data(), n, h);
    direct.code(obs->data(), n, h, mu, sigma);
    inference::kl_to_standard_normal(mu, sigma, expected.data());
    for (int i = 0; i < n; ++i) EXPECT_NEAR(got[i], expected[i], 1e-6f * std::abs(expected[i]) + 1e-7f) << i;
  }
  EXPECT_EQ(memoized.cache_counts().lookups, 4 * n);
  EXPECT_EQ(memoized.cache_counts().hits, 3 * n) << "every step after the first reuses the first step's gates";
}
