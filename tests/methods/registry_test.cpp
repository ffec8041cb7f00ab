// The method registry: every method case has its entry, every bonus kind the
// method whose model scores it, and a kind without a model needs none.
#include <gtest/gtest.h>

#include <stdexcept>

#include "common/methods/learner_registry.h"
#include "common/methods/registry.h"

using namespace irvic;

TEST(MethodRegistryTest, EveryMethodCaseHasItsOwnEntryAndNoneChosenIsAnError) {
  for (const auto method : {proto::MethodConfig::kGoal, proto::MethodConfig::kOptions, proto::MethodConfig::kInfobot}) {
    EXPECT_EQ(methods::method_entry(method).method, method);
    EXPECT_NE(methods::method_entry(method).make_actor_policy, nullptr);
    EXPECT_EQ(methods::learner_entry(method).method, method);
    EXPECT_NE(methods::learner_entry(method).make_learner, nullptr);
  }
  EXPECT_THROW(methods::method_entry(proto::MethodConfig::METHOD_NOT_SET), std::invalid_argument);
  EXPECT_THROW(methods::learner_entry(proto::MethodConfig::METHOD_NOT_SET), std::invalid_argument);
}

TEST(MethodRegistryTest, EachModelBonusKindNamesAMethodThatServesIt) {
  using proto::BonusConfig;
  for (const auto kind : {BonusConfig::IRVIC, BonusConfig::DIAYN, BonusConfig::RANDOM_NETWORK}) {
    EXPECT_EQ(methods::bonus_source_method(kind), proto::MethodConfig::kOptions) << BonusConfig::Kind_Name(kind);
  }
  EXPECT_EQ(methods::bonus_source_method(BonusConfig::INFOBOT), proto::MethodConfig::kInfobot);
  for (int k = BonusConfig::Kind_MIN; k <= BonusConfig::Kind_MAX; ++k) {
    if (!BonusConfig::Kind_IsValid(k)) continue;
    const auto source = methods::bonus_source_method(static_cast<BonusConfig::Kind>(k));
    if (source == proto::MethodConfig::METHOD_NOT_SET) continue;
    const auto& entry = methods::method_entry(source);
    EXPECT_NE(methods::learner_entry(source).frozen_state, nullptr) << entry.label;
    EXPECT_NE(entry.make_state_bonus, nullptr) << entry.label;
  }
  EXPECT_EQ(methods::method_entry(proto::MethodConfig::kGoal).make_state_bonus, nullptr);
  EXPECT_EQ(methods::learner_entry(proto::MethodConfig::kGoal).frozen_state, nullptr);
}

TEST(MethodRegistryTest, AKindWithoutAModelNeedsNoFrozenModelAndAModelKindRefusesNone) {
  proto::BonusConfig config;
  const env::ObservationLayout layout(3);
  for (const auto kind : {proto::BonusConfig::NONE, proto::BonusConfig::COUNT, proto::BonusConfig::HEURISTIC}) {
    config.set_kind(kind);
    EXPECT_EQ(methods::make_state_bonus_model(config, nullptr, layout), nullptr);
  }
  config.set_kind(proto::BonusConfig::IRVIC);
  EXPECT_THROW(methods::make_state_bonus_model(config, nullptr, layout), std::invalid_argument);
}
