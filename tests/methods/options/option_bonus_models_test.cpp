// The frozen-model bonuses: IR-VIC's from an encoder with known weights,
// DIAYN's KL on known action distributions, the random network's init.
#include <gtest/gtest.h>

#include <cmath>

#include "common/methods/options/option_bonus_models.h"
#include "common/methods/options/random_network.h"
#include "common/methods/registry.h"
#include "common/models/flat_parameters.h"

using namespace irvic;

namespace {

// An encoder whose every weight is 0: the GRU state stays 0, so z's mean is
// mu's bias and its pre-softplus std is std's bias, whatever the input.
bonus::FrozenModel constant_encoder(const std::vector<float>& mu, float pre_std, int options) {
  bonus::FrozenModel m;
  auto* oc = m.source.mutable_method()->mutable_options();
  oc->set_hidden(8);
  oc->set_z_dim(static_cast<int>(mu.size()));
  oc->set_max_options(4);
  m.source.mutable_env()->set_name("MultiRoom-N2-S4-V3");
  m.source.mutable_env()->set_goal(false);
  models::OptionAgent agent(env::ObservationLayout(3), 8, static_cast<int>(mu.size()), 4);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : agent->named_parameters()) {
      p.value().zero_();
      if (p.key() == "encoder.mu.bias") p.value().copy_(torch::tensor(mu));
      if (p.key() == "encoder.std.bias") p.value().fill_(pre_std);
    }
  }
  models::FlatParameters flat(*agent);
  m.signature = "options:" + flat.signature();
  m.parameters.assign(flat.data(), flat.data() + flat.size());
  m.state.push_back({"options", {1}, {static_cast<float>(options)}});
  return m;
}

std::vector<float> some_observations(int n) {
  const env::ObservationLayout layout(3);
  std::vector<float> obs(static_cast<size_t>(n) * layout.size);
  for (size_t i = 0; i < obs.size(); ++i) obs[i] = static_cast<float>((i * 7) % 3 == 0);
  return obs;
}

}  // namespace

TEST(OptionInformationBonus, IsTheKlOfTheEncodersGaussianToTheStandardNormal) {
  const float pre_std = 0.2f;
  const double sigma = std::log1p(std::exp(pre_std)) + 1e-6;
  const std::vector<float> mu{1.0f, -0.5f};
  const auto frozen = constant_encoder(mu, pre_std, 3);
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::IRVIC);
  auto model = methods::make_state_bonus_model(config, &frozen, env::ObservationLayout(3));
  ASSERT_NE(model, nullptr);
  const auto obs = some_observations(5);
  std::vector<float> b(5);
  model->compute(obs.data(), 5, b.data());
  double expected = 0.0;
  for (float m : mu) expected += 0.5 * (m * m + sigma * sigma - 1.0 - std::log(sigma * sigma));
  for (float v : b) EXPECT_NEAR(v, expected, 1e-5);
}

TEST(DiaynBonus, NeedsADiaynModel) {
  const auto frozen = constant_encoder({0.0f}, 0.0f, 2);
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::DIAYN);
  EXPECT_THROW(methods::make_state_bonus_model(config, &frozen, env::ObservationLayout(3)), std::invalid_argument);
}

TEST(RandomNetworkBonus, IsAnUntrainedEncoderFixedByItsSeed) {
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::RANDOM_NETWORK);
  const auto a = bonus::make_random_option_encoder(config, 3);
  const auto b = bonus::make_random_option_encoder(config, 3);
  config.set_random_seed(2);
  const auto c = bonus::make_random_option_encoder(config, 3);
  EXPECT_EQ(a.parameters, b.parameters) << "every learner serves the same network for a seed";
  EXPECT_NE(a.parameters, c.parameters);
  EXPECT_EQ(bonus::frozen_option_count(a), 2);
  auto model = methods::make_state_bonus_model(config, &a, env::ObservationLayout(3));
  const auto obs = some_observations(4);
  std::vector<float> v(4);
  model->compute(obs.data(), 4, v.data());
  for (float x : v) {
    EXPECT_TRUE(std::isfinite(x));
    EXPECT_GT(x, 0.0f);
  }
}

TEST(FrozenModelBonus, RefusesAModelOfAnotherViewSize) {
  const auto frozen = constant_encoder({0.0f}, 0.0f, 2);
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::IRVIC);
  EXPECT_THROW(methods::make_state_bonus_model(config, &frozen, env::ObservationLayout(7)), std::invalid_argument);
}

TEST(RandomNetworkBonus, RescalingMakesItsMeanOverTheSampleOne) {
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::RANDOM_NETWORK);
  auto model = bonus::make_random_option_encoder(config, 3);
  const auto obs = some_observations(16);
  const env::ObservationLayout layout(3);
  std::vector<float> raw(16), scaled(16);
  methods::make_state_bonus_model(config, &model, layout)->compute(obs.data(), 16, raw.data());
  const float scale = bonus::rescale_to_unit_mean(model, config, obs.data(), 16, layout);
  methods::make_state_bonus_model(config, &model, layout)->compute(obs.data(), 16, scaled.data());
  double mean = 0.0;
  for (int i = 0; i < 16; ++i) {
    mean += scaled[i] / 16.0;
    EXPECT_NEAR(scaled[i], scale * raw[i], 1e-5 * scale * raw[i]);
  }
  EXPECT_NEAR(mean, 1.0, 1e-5);
  EXPECT_FLOAT_EQ(bonus::rescale_to_unit_mean(model, config, obs.data(), 16, layout), scale)
      << "rescaling again starts from the raw values";
}

TEST(FrozenModelBonus, IsMemoizedPerObservationAndKeepsTheModelsValues) {
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::RANDOM_NETWORK);
  const auto frozen = bonus::make_random_option_encoder(config, 3);
  const env::ObservationLayout layout(3);
  bonus::OptionInformationBonus direct(frozen, layout);
  auto memoized = methods::make_state_bonus_model(config, &frozen, layout);
  const int n = 8;
  std::vector<float> obs(static_cast<size_t>(n) * layout.size, 0.0f);
  for (int r = 0; r < n; ++r) obs[static_cast<size_t>(r) * layout.size + r] = 1.0f;  // distinct rows
  std::vector<float> alone(n);
  for (int r = 0; r < n; ++r) direct.compute(obs.data() + r * layout.size, 1, &alone[r]);
  std::vector<float> first(n), again(n);
  memoized->compute(obs.data(), n, first.data());
  std::vector<float> reversed;
  for (int r = n - 1; r >= 0; --r) {
    reversed.insert(reversed.end(), obs.begin() + r * layout.size, obs.begin() + (r + 1) * layout.size);
  }
  memoized->compute(reversed.data(), n, again.data());
  for (int r = 0; r < n; ++r) {
    EXPECT_NEAR(first[r], alone[r], 1e-5f * alone[r]) << "row " << r;
    EXPECT_EQ(again[n - 1 - r], first[r]) << "a seen observation gets its stored value";
  }
  EXPECT_NE(first[0], first[1]) << "the rows differ, so the check above compares different values";
}
