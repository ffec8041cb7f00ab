// Option discovery's decoder confusion and merged-option rule inside the
// learner: the reports land in the metrics, and a moved option takes an
// unused slot's untrained encoder column while that slot keeps the old one.
#include <gtest/gtest.h>

#include <cmath>

#include "common/methods/learner_registry.h"
#include "common/methods/method.h"
#include "common/methods/options/option_nets.h"
#include "tests/learner/goal_rollouts.h"

using namespace irvic;
using irvic::testing::metric;

namespace {

constexpr int kHidden = 16, kSlots = 8;

// K grows 2 -> 4 at update 2; every second update reports the confusion and,
// from update 4 (the first report of K 4's episodes), moves an option of any
// pair above 0.01 (all of them), into slots 7, 6, 5, 4.
proto::RunConfig merging_config() {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' max_steps: 5 goal: false doors_open: true spawn: 'first_room' "
      "layouts { fixed: true } } a2c { batch_envs: 8 rollout_steps: 5 } "
      "method { options { hidden: 16 z_dim: 4 max_options: 8 curriculum_max_options: 4 curriculum_interval: 2 "
      "curriculum_window: 2 curriculum_threshold: 0.01 merged_option_threshold: 0.01 merged_option_reports: 1 "
      "stratified_options: true } }",
      "test");
  config::validate(cfg);
  return cfg;
}

// Offset in the flat parameters of the encoder GRU's input weights [3H, In].
int64_t weight_ih_offset(const proto::RunConfig& cfg) {
  models::OptionAgent agent(methods::observation_layout(cfg), kHidden, 4, kSlots);
  int64_t offset = 0;
  for (const auto& p : agent->named_parameters()) {
    if (p.key() == "encoder.gru.weight_ih") return offset;
    offset += p.value().numel();
  }
  throw std::logic_error("no encoder.gru.weight_ih");
}

std::vector<float> column(const methods::LearnerMethod& m, int64_t offset, int in, int col) {
  std::vector<float> c;
  for (int r = 0; r < 3 * kHidden; ++r) c.push_back(m.parameters()[offset + static_cast<int64_t>(r) * in + col]);
  return c;
}

}  // namespace

TEST(MergedOptionTest, ConfusedOptionTakesAnUntrainedSlotAndTheReportsReachTheMetrics) {
  const auto cfg = merging_config();
  auto learner = methods::make_learner_method(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  const int64_t offset = weight_ih_offset(cfg);
  const int in = kHidden + 4 + kSlots;
  const int first_option_column = kHidden + 4;
  auto update = [&](uint64_t version) {
    rollouts.policy().set_parameters(
        {version, learner->parameters(), learner->parameter_count(), learner->actor_state()});
    return learner->update(rollouts.next(version));
  };
  const auto m1 = update(0);
  EXPECT_TRUE(std::isnan(metric(m1, "confusion_pair"))) << "update 1 is no report";
  const auto m2 = update(1);
  EXPECT_EQ(metric(m2, "K"), 4);
  std::string artifact;
  EXPECT_FALSE(learner->artifact_improved(&artifact)) << "no artifact with K 4's options untrained";
  EXPECT_TRUE(std::isfinite(metric(m2, "confusion_pair"))) << "update 2 reports K 2's confusion";
  EXPECT_TRUE(std::isnan(metric(m2, "option_moved"))) << "nothing moves while the episodes are of K 2";
  EXPECT_EQ(metric(m2, "curriculum_decision"), 0) << "grew";
  EXPECT_NE(metric(m2, "confusion_0_1"), -1) << "the whole matrix is in a report's row";
  update(2);
  const std::vector<float> untrained = column(*learner, offset, in, first_option_column + 7);
  {
    // Stratified: K 4 over 8 envs is two permutations of the 4 options.
    rollouts.policy().set_parameters({3, learner->parameters(), learner->parameter_count(), learner->actor_state()});
    const int32_t* o = rollouts.next(3).data.field("option").as<int32_t>();
    for (int block = 0; block < 2; ++block) {
      std::vector<int> seen(4, 0);
      for (int i = 0; i < 4; ++i) ++seen.at(static_cast<size_t>(o[4 * block + i]));
      EXPECT_EQ(seen, std::vector<int>(4, 1)) << "block " << block;
    }
  }
  const auto m4 = update(3);
  const double moved = metric(m4, "option_moved");

  ASSERT_TRUE(std::isfinite(moved)) << "every pair is above 0.01";
  EXPECT_EQ(metric(m4, "options_moved"), 1);
  EXPECT_EQ(column(*learner, offset, in, first_option_column + static_cast<int>(moved)), untrained)
      << "the moved option starts from slot 7's initialization";
  EXPECT_NE(column(*learner, offset, in, first_option_column + 7), untrained) << "slot 7 holds the old option";
  EXPECT_FALSE(learner->artifact_improved(&artifact)) << "no artifact with a moved option untrained";
  for (uint64_t v = 4; v < 12; ++v) update(v);
  EXPECT_TRUE(learner->artifact_improved(&artifact)) << "update 12 moved nothing: no slot is left";
  EXPECT_EQ(metric(update(12), "options_moved"), 4) << "slots 7..4 above the curriculum's K 4, then no more";
}

TEST(MergedOptionTest, MovesAtTheCeilingStopAtTheirLimit) {
  // The same run, with K 4 the ceiling from update 2 on: every pair is above
  // 0.01 from the first report of K 4's episodes on (updates 4, 6, 8, ...),
  // and one option moves (at update 4), then no more.
  auto cfg = merging_config();
  cfg.mutable_method()->mutable_options()->set_merged_option_moves_at_ceiling(1);
  auto learner = methods::make_learner_method(cfg);
  irvic::testing::GoalRollouts rollouts(cfg, 5);
  for (uint64_t version = 0; version < 10; ++version) {
    rollouts.policy().set_parameters(
        {version, learner->parameters(), learner->parameter_count(), learner->actor_state()});
    const auto m = learner->update(rollouts.next(version));
    if (version >= 1) {
      EXPECT_EQ(metric(m, "K"), 4);
    }
    EXPECT_EQ(std::isfinite(metric(m, "option_moved")), version + 1 == 4) << "update " << version + 1;
    EXPECT_EQ(metric(m, "options_moved"), version + 1 >= 4 ? 1 : 0) << "update " << version + 1;
  }
}
