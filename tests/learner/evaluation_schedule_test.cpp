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
#include <tuple>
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

// A goal-driven N3S4 config validating every 100 env steps, with `evaluation` extra fields.
proto::RunConfig validating_config(int episodes, const std::string& extra = "") {
  auto cfg = config::parse_run_config(
      "env { name: 'MultiRoom-N3-S4-V3' max_steps: 400 } method { goal {} } "
      "evaluation { interval_env_steps: 100 episodes: " + std::to_string(episodes) + " " + extra + " }",
      "test");
  config::validate(cfg);
  return cfg;
}

// An empty directory of its own under /tmp.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("irvic-evaluation-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(EvaluationSchedule, ValidatesACopyOfTheParametersAsTheyWereWhenItCameDue) {
  const auto cfg = validating_config(32);
  methods::GoalLearner learner(cfg);
  const fs::path dir = fresh_dir("schedule");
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

// The paper's rule: the highest validation success, a tie broken by the
// average return (a higher return alone does not win).
TEST(EvaluationSchedule, TheBestIsTheHighestValidationSuccessThenTheHighestReturn) {
  learner::EvaluationResult best;
  best.success_rate = 0.5;
  best.average_return = 0.3;
  learner::EvaluationResult more_return = best, more_success = best, tie_lower = best;
  more_return.success_rate = 0.4;
  more_return.average_return = 0.9;
  more_success.success_rate = 0.6;
  more_success.average_return = 0.1;
  tie_lower.average_return = 0.2;
  learner::EvaluationResult tie_higher = best;
  tie_higher.average_return = 0.4;
  EXPECT_FALSE(learner::better_validation(more_return, best));
  EXPECT_TRUE(learner::better_validation(more_success, best));
  EXPECT_FALSE(learner::better_validation(tie_lower, best));
  EXPECT_TRUE(learner::better_validation(tie_higher, best));
  EXPECT_FALSE(learner::better_validation(best, best)) << "an equal result keeps the earlier parameters";
}

// A resume from the checkpoint at 200 env steps cuts the evaluations after it
// (and a line a crash cut short), which the resumed run does again.
TEST(EvaluationSchedule, AResumeCutsTheEvaluationsAfterItsCheckpoint) {
  const auto cfg = validating_config(4);
  const fs::path dir = fresh_dir("resume");
  const std::string header =
      "env_steps,version,split,parameters,episodes,success_rate,average_return,episode_length,elapsed_s,"
      "rooms_reached\n";
  std::ofstream(dir / "evaluation.csv") << header << "100,1,validation,current,4,0,0,400,1,1\n"
                                        << "200,2,validation,current,4,0,0,400,2,1\n"
                                        << "300,3,validation,current,4,0,0,400,3,1\n"
                                        << "400,4,validation,curr";
  {
    auto schedule = learner::EvaluationSchedule::make(cfg, dir.string(), [] { return 0.0; });
    EXPECT_EQ(schedule->start_at(200), 1u) << "the row at 300 (the partial one is not a row)";
  }
  const auto rows = csv_rows((dir / "evaluation.csv").string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], "100");
  EXPECT_EQ(rows[1][0], "200");
  {
    auto fresh = learner::EvaluationSchedule::make(cfg, (dir / "none").string(), [] { return 0.0; });
    EXPECT_EQ(fresh->start_at(0), 0u) << "a new run has nothing to cut";
  }
  std::ofstream(dir / "evaluation.csv", std::ios::app) << "garbage,1\n";
  {
    auto schedule = learner::EvaluationSchedule::make(cfg, dir.string(), [] { return 0.0; });
    try {
      schedule->start_at(200);
      ADD_FAILURE() << "a line that is no row must stop the resume";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("line 4 is not an evaluation row ('garbage,1'); move the file aside"),
                std::string::npos)
          << e.what();
    }
  }
  fs::remove_all(dir);
}

// evaluation.keep_validated_parameters: the keeper gets each validation's
// parameters as they were when it came due, in order, on the schedule's thread.
TEST(EvaluationSchedule, TheKeeperGetsEveryValidationsParameters) {
  const auto cfg = validating_config(4, "keep_validated_parameters: true");
  methods::GoalLearner learner(cfg);
  const fs::path dir = fresh_dir("keeper");
  std::vector<float> params(learner.parameters(), learner.parameters() + learner.parameter_count());
  const std::vector<float> first = params;
  std::vector<std::tuple<uint64_t, uint64_t, std::vector<float>>> kept;
  {
    auto schedule = learner::EvaluationSchedule::make(cfg, dir.string(), [] { return 0.0; });
    schedule->keep_validated([&kept](uint64_t version, uint64_t env_steps, const std::vector<float>& p) {
      kept.emplace_back(version, env_steps, p);
    });
    schedule->start_at(0);
    schedule->maybe_validate({1, params.data(), learner.parameter_count(), learner.actor_state()}, 100);
    for (float& x : params) x *= 0.5f;  // training goes on
    schedule->maybe_validate({2, params.data(), learner.parameter_count(), learner.actor_state()}, 200);
    schedule->wait_idle();
  }
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(std::get<0>(kept[0]), 1u);
  EXPECT_EQ(std::get<1>(kept[1]), 200u);
  EXPECT_EQ(std::get<2>(kept[0]), first);
  EXPECT_EQ(std::get<2>(kept[1]), params);
  fs::remove_all(dir);
}
