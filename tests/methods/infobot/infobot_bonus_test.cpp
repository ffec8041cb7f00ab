// InfoBot: its beta schedule, and the transfer bonus of a frozen InfoBot whose
// recurrent state runs over each episode and restarts with the next.
#include <gtest/gtest.h>

#include <cmath>

#include "common/methods/infobot/infobot.h"
#include "common/methods/infobot/infobot_bonus.h"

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
