// Validations off the update's path: each runs on the schedule's thread on a
// copy of the parameters taken when it came due, so what the caller does to
// its parameters afterwards changes nothing, and its result is the one the
// same parameters and seed give on the caller's thread.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/run_config.h"
#include "common/env/seed_streams.h"
#include "common/methods/goal/goal_a2c.h"
#include "learner/evaluation_schedule.h"

using namespace irvic;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(EvaluationSchedule, ValidatesACopyOfTheParametersAsTheyWereWhenItCameDue) {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N3-S4-V3' max_steps: 400 } method { goal {} } "
      "evaluation { interval_env_steps: 100 episodes: 32 }",
      "test");
  config::validate(cfg);
  methods::GoalLearner learner(cfg);
  const fs::path dir = fs::temp_directory_path() / ("irvic-evaluation-schedule-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<float> first(learner.parameters(), learner.parameters() + learner.parameter_count());
  std::vector<float> second = first;
  for (size_t i = 0; i < second.size(); i += 3) second[i] *= -2.0f;  // another policy

  std::vector<float> params = first;
  {
    auto schedule = learner::EvaluationSchedule::make(cfg, dir.string(), [] { return 0.0; });
    ASSERT_NE(schedule, nullptr);
    schedule->start_at(0);
    schedule->maybe_validate({1, params.data(), learner.parameter_count(), learner.actor_state()}, 100);
    params = second;  // the update goes on while the first validation runs
    schedule->maybe_validate({2, params.data(), learner.parameter_count(), learner.actor_state()}, 200);
    std::fill(params.begin(), params.end(), 0.0f);
    // Not due: the next validation is at 300.
    schedule->maybe_validate({3, params.data(), learner.parameter_count(), learner.actor_state()}, 250);
    const auto best = schedule->checkpoint_state();  // waits for both
    ASSERT_TRUE(best.has_value());
    EXPECT_TRUE(best->version == 1 || best->version == 2);
    EXPECT_EQ(best->parameters, best->version == 1 ? first : second);
  }
  const auto rows = csv_rows((dir / "evaluation.csv").string());
  ASSERT_EQ(rows.size(), 2u) << "two validations came due";
  const learner::Evaluator on_this_thread(cfg, env::LayoutSplit::Validation);
  const std::vector<const std::vector<float>*> policies{&first, &second};
  for (size_t k = 0; k < 2; ++k) {
    const uint64_t steps = 100 * (k + 1);
    const auto expected = on_this_thread.run(
        {k + 1, policies[k]->data(), learner.parameter_count(), learner.actor_state()},
        env::seed_streams::validation_actions(cfg.seed(), steps));
    ASSERT_GE(rows[k].size(), 10u);
    EXPECT_EQ(rows[k][0], std::to_string(steps));
    EXPECT_EQ(rows[k][1], std::to_string(k + 1));
    EXPECT_NEAR(std::stod(rows[k][6]), expected.average_return, 1e-5) << "validation " << k;
    EXPECT_NEAR(std::stod(rows[k][9]), expected.rooms_reached, 1e-5) << "validation " << k;
  }
  EXPECT_NE(rows[0][9], rows[1][9]) << "the two policies get around differently, so the check above tells them apart";
  fs::remove_all(dir);
}
