// The frozen-model bonuses: IR-VIC's from an encoder with known weights, the
// Eigen bonuses against the LibTorch modules they mirror, the random
// network's init.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/bonus/memoized_bonus.h"
#include "common/env/env.h"
#include "common/methods/options/option_bonus_models.h"
#include "common/methods/options/random_network.h"
#include "common/methods/registry.h"
#include "common/methods/options/option_nets.h"
#include "common/models/flat_parameters.h"
#include "common/models/option_measures.h"
#include "tests/methods/forward_comparison.h"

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

TEST(FrozenModelBonus, IsMemoizedOnTheViewAndDirectionAloneWithTheModelsValues) {
  // Real N6S25 observations over fresh layouts: the same view and direction
  // comes back at other positions and with other goals, and the frozen
  // encoder reads neither, so those are cache hits with the model's value.
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::RANDOM_NETWORK);
  const auto frozen = bonus::make_random_option_encoder(config, 3);
  const env::ObservationLayout layout(3);
  const env::ObservationEncoder encoder(3);
  env::Env world(env::env_spec_from_name("MultiRoom-N6-S25-V3"), 4);
  std::mt19937 rng(5);
  std::vector<float> obs;
  for (uint64_t layout_seed = 0; layout_seed < 20; ++layout_seed) {
    world.reset(layout_seed);
    for (int t = 0; t < 50; ++t) {
      obs.resize(obs.size() + static_cast<size_t>(layout.size));
      encoder.encode(world.world(), obs.data() + obs.size() - layout.size);
      const auto outcome = world.step(static_cast<env::Action>(rng() % 3));  // left, right, forward
      if (outcome.terminated || outcome.truncated) world.reset(layout_seed);
    }
  }
  const int n = static_cast<int>(obs.size() / layout.size);
  bonus::OptionInformationBonus direct(frozen, layout);
  auto model = methods::make_state_bonus_model(config, &frozen, layout);
  auto* memoized = dynamic_cast<bonus::MemoizedStateBonus*>(model.get());
  ASSERT_NE(memoized, nullptr);
  std::vector<float> memo(static_cast<size_t>(n));
  for (int i = 0; i < n; i += 64) memoized->compute(obs.data() + i * layout.size, std::min(64, n - i), memo.data() + i);
  for (int i = 0; i < n; ++i) {
    float alone = 0.0f;
    direct.compute(obs.data() + i * layout.size, 1, &alone);
    ASSERT_NEAR(memo[i], alone, 1e-6f * std::abs(alone) + 1e-7f) << "observation " << i;
  }
  EXPECT_EQ(memoized->lookups(), n);
  EXPECT_GT(memoized->hits(), n / 2) << "few distinct views and directions among " << n << " observations";
  EXPECT_EQ(memoized->hits(), n - memoized->cache().size()) << "each miss stored its key";
}

namespace {

// A frozen option model of random (perturbed) weights for `view`, and what the
// learner's LibTorch modules make of it: the encoder's Gaussian for every
// (observation, option) from a zero state, [n, K, z].
struct TorchOptionModel {
  TorchOptionModel(int view, int k, proto::OptionConfig::Objective objective)
      : layout(view), agent(layout, 32, 6, 8, 1.0) {
    torch::manual_seed(21);
    models::FlatParameters flat(*agent);
    irvic::testing::perturb(flat);
    if (objective == proto::OptionConfig::DIAYN) {
      // A sharper policy, so that the options' action distributions differ
      // well beyond the tolerance.
      torch::NoGradGuard no_grad;
      for (auto& p : agent->named_parameters()) {
        if (p.key().rfind("policy.actor", 0) == 0) p.value().mul_(5.0);
      }
    }
    auto* oc = frozen.source.mutable_method()->mutable_options();
    oc->set_hidden(32);
    oc->set_z_dim(6);
    oc->set_max_options(8);
    oc->set_objective(objective);
    frozen.source.mutable_env()->set_view_size(view);
    frozen.source.mutable_env()->set_goal(false);
    frozen.signature = "options:" + flat.signature();
    frozen.parameters.assign(flat.data(), flat.data() + flat.size());
    frozen.state.push_back({"options", {1}, {static_cast<float>(k)}});
    options = k;
  }
  models::Gaussian codes(const torch::Tensor& obs) {
    const int64_t n = obs.size(0);
    const auto base = agent->encoder->inputs(obs, torch::zeros({n, 8}));
    const int64_t width = base.size(1);
    auto inputs = base.unsqueeze(1).expand({n, options, width}).clone();
    inputs.narrow(2, width - 8, options).add_(torch::eye(options));
    const auto state = agent->encoder->gru()->step(inputs.view({n * options, width}), torch::zeros({n * options, 32}));
    const models::Gaussian g = agent->encoder->head(state);
    return {g.mu.view({n, options, -1}), g.sigma.view({n, options, -1})};
  }
  env::ObservationLayout layout;
  models::OptionAgent agent;
  bonus::FrozenModel frozen;
  int options = 0;
};

void expect_close(const torch::Tensor& expected, const std::vector<float>& actual, const char* what) {
  ASSERT_EQ(expected.numel(), static_cast<int64_t>(actual.size()));
  for (size_t i = 0; i < actual.size(); ++i) {
    const float e = expected[static_cast<int64_t>(i)].item<float>();
    EXPECT_NEAR(actual[i], e, 1e-5f * std::max(1.0f, std::abs(e))) << what << ", observation " << i;
  }
}

}  // namespace

TEST(OptionInformationBonus, EigenMatchesTheLibTorchEncoderOn3And7Views) {
  for (const int view : {3, 7}) {
    SCOPED_TRACE("view " + std::to_string(view));
    TorchOptionModel model(view, 5, proto::OptionConfig::IRVIC);
    proto::BonusConfig config;
    config.set_kind(proto::BonusConfig::IRVIC);
    auto bonus = methods::make_state_bonus_model(config, &model.frozen, model.layout);
    torch::InferenceMode inference;
    const auto obs = irvic::testing::random_observations(model.layout, 11);
    std::vector<float> b(11);
    bonus->compute(obs.data_ptr<float>(), 11, b.data());
    const auto expected = models::kl_to_standard_normal(model.codes(obs)).mean(1);
    EXPECT_GT(expected.std().item<float>(), 1e-3f) << "observations score differently, so every row is checked";
    expect_close(expected, b, "IR-VIC bonus");
  }
}

TEST(DiaynBonus, EigenMatchesTheLibTorchPolicyOn3And7Views) {
  for (const int view : {3, 7}) {
    SCOPED_TRACE("view " + std::to_string(view));
    TorchOptionModel model(view, 4, proto::OptionConfig::DIAYN);
    proto::BonusConfig config;
    config.set_kind(proto::BonusConfig::DIAYN);
    auto bonus = methods::make_state_bonus_model(config, &model.frozen, model.layout);
    torch::InferenceMode inference;
    const int64_t n = 9;
    const auto obs = irvic::testing::random_observations(model.layout, n);
    std::vector<float> b(n);
    bonus->compute(obs.data_ptr<float>(), static_cast<int>(n), b.data());
    const auto z = model.codes(obs).mu;
    const auto features = model.agent->policy->features(obs);
    const auto f = features.unsqueeze(1).expand({n, 4, features.size(1)}).reshape({n * 4, -1});
    const auto log_pi =
        torch::log_softmax(model.agent->policy->logits(f, z.reshape({n * 4, -1})), -1).view({n, 4, -1});
    const auto expected = models::kl_to_option_mixture(log_pi).mean(1);
    EXPECT_GT(expected.max().item<float>(), 1e-3f) << "the options act differently, so the KL is not trivially 0";
    expect_close(expected, b, "DIAYN bonus");
  }
}

TEST(FrozenModelBonus, RefusesParametersOfAnotherNetwork) {
  TorchOptionModel model(3, 2, proto::OptionConfig::IRVIC);
  model.frozen.source.mutable_method()->mutable_options()->set_z_dim(4);
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::IRVIC);
  EXPECT_THROW(methods::make_state_bonus_model(config, &model.frozen, model.layout), std::invalid_argument);
}
