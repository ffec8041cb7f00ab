// The held-out evaluation's progress measure: rooms_reached counts the rooms
// whose interior the agent entered, the start room included.
#include <gtest/gtest.h>

#include "common/config/run_config.h"
#include "common/methods/goal/goal_a2c.h"
#include "learner/evaluator.h"

using namespace irvic;

namespace {
learner::EvaluationResult evaluate_untrained(const std::string& env_text, int episodes) {
  auto cfg = config::parse_run_config(env_text + " method { goal {} } evaluation { episodes: " +
                                          std::to_string(episodes) + " }",
                                      "test");
  config::validate(cfg);
  methods::GoalLearner learner(cfg);
  const learner::Evaluator evaluator(cfg, env::LayoutSplit::Validation);
  return evaluator.run({1, learner.parameters(), learner.parameter_count(), learner.actor_state()}, 7);
}
}  // namespace

TEST(EvaluatorTest, RoomsReachedCountsTheStartRoomAndEveryRoomEntered) {
  // 60 steps: a near-uniform policy rarely leaves room 0 of 3.
  const auto short_episodes = evaluate_untrained("env { name: 'MultiRoom-N3-S4-V3' }", 128);
  EXPECT_GE(short_episodes.rooms_reached, 1.0);
  EXPECT_LE(short_episodes.rooms_reached, 3.0);
  // Every success ended in the last room.
  EXPECT_GE(short_episodes.rooms_reached, 1.0 + 2.0 * short_episodes.success_rate);
  // 2000 steps: it wanders through most doors.
  const auto long_episodes = evaluate_untrained("env { name: 'MultiRoom-N3-S4-V3' max_steps: 2000 }", 128);
  EXPECT_GT(long_episodes.rooms_reached, short_episodes.rooms_reached + 0.5)
      << "60 steps: " << short_episodes.rooms_reached << ", 2000 steps: " << long_episodes.rooms_reached;
  EXPECT_GE(long_episodes.rooms_reached, 1.0 + 2.0 * long_episodes.success_rate);
}

TEST(EvaluatorTest, SameParametersAndSeedGiveTheSameResult) {
  const auto a = evaluate_untrained("env { name: 'MultiRoom-N3-S4-V3' }", 64);
  const auto b = evaluate_untrained("env { name: 'MultiRoom-N3-S4-V3' }", 64);
  EXPECT_EQ(a.rooms_reached, b.rooms_reached);
  EXPECT_EQ(a.average_return, b.average_return);
}

TEST(EvaluatorTest, ALayoutListOfTheValidationSeedsScoresAsTheValidationSplitAndOthersDiffer) {
  auto cfg = config::parse_run_config("env { name: 'MultiRoom-N3-S4-V3' } method { goal {} } evaluation { episodes: 64 }",
                                      "test");
  config::validate(cfg);
  methods::GoalLearner learner(cfg);
  const methods::ParameterView params{1, learner.parameters(), learner.parameter_count(), learner.actor_state()};
  env::LayoutChoice validation_seeds;
  validation_seeds.mode = env::LayoutChoice::Mode::List;
  for (uint64_t i = 0; i < 64; ++i) validation_seeds.seeds.push_back(env::layout_seed(env::LayoutSplit::Validation, i));
  const auto split = learner::Evaluator(cfg, env::LayoutSplit::Validation).run(params, 7);
  const auto listed = learner::Evaluator(cfg, validation_seeds).run(params, 7);
  // The untrained policy never succeeds (return 0, 60 steps); how far it gets tells the layouts apart.
  EXPECT_EQ(listed.rooms_reached, split.rooms_reached);
  EXPECT_EQ(listed.average_return, split.average_return);
  env::LayoutChoice others = validation_seeds;
  for (auto& s : others.seeds) s = 5000 + s % 1000;
  EXPECT_NE(learner::Evaluator(cfg, others).run(params, 7).rooms_reached, split.rooms_reached)
      << "other layouts, other episodes";
}
