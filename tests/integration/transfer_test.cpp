// Transfer end to end, CI-sized: goal-driven A2C with the count bonus, in
// the committed config (the authors' setup, transfer_gap.md D1-D10), learns
// MultiRoom-N5-S4 within the paper's 5e5-step budget and keeps it to the
// end: the final parameters must not have collapsed. A run is a function of
// its seed on one machine (max_policy_lag 0, min_actors 2), but
// floating-point results differ between machines. Measured over seeds 1-20
// (2026-12-15, AMD EPYC): best-by-validation test success 0.996-1.00 and
// final 0.996-1.00 in all 20; without the config's lr decay final 0.875-1.00;
// the setup before (16 envs, CNN trunk, no advantage normalization) gave best
// 0.05-1.00 and final 0.00-1.00 over seeds 1-5 (final >= 0.75 in 1 of 5).
// irvic-evaluate then reproduces the logged test evaluations from the last
// checkpoint, and from the parameters the run kept at every validation.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/integration/process.h"

namespace fs = std::filesystem;
using irvic::testing::Process;
using irvic::testing::read_text;

TEST(TransferTest, CountBonusLearnsMultiRoomN5S4AndTheFinalParametersKeepIt) {
  const std::string bin = IRVIC_BIN_DIR, source = IRVIC_SOURCE_DIR;
  const std::string run_dir = (fs::temp_directory_path() / ("irvic_transfer_" + std::to_string(::getpid()))).string();
  fs::remove_all(run_dir);
  fs::create_directories(run_dir);
  Process learner({bin + "/irvic-learner", "--config", source + "/configs/transfer/multiroom_n5s4.pbtxt", "--run-dir",
                   run_dir, "--embedded-actors", "2", "--set", "runtime.learner_url=inproc://transfer", "--set",
                   "runtime.min_actors=2", "--set", "method.goal.bonus.kind=COUNT", "--set", "seed=1", "--set",
                   "evaluation.keep_validated_parameters=true", "--quiet"},
                  run_dir + "/learner.log");
  ASSERT_EQ(learner.wait(400), 0) << read_text(run_dir + "/learner.log");
  const nlohmann::json e = nlohmann::json::parse(read_text(run_dir + "/evaluation.json"));
  EXPECT_GE(e["best"]["test"]["success_rate"].get<double>(), 0.9) << e.dump();
  EXPECT_GE(e["final"]["test"]["success_rate"].get<double>(), 0.75) << "the final parameters collapsed: " << e.dump();
  EXPECT_EQ(e["final"]["test"]["episodes"].get<int>(), 256);
  const std::string csv = read_text(run_dir + "/evaluation.csv");
  EXPECT_NE(csv.find("500000,6250,validation,current,256"), std::string::npos) << "20 validations, the last at the end";
  const auto& final_test = e["final"]["test"];
  const double rooms = final_test["rooms_reached"].get<double>();
  EXPECT_GE(rooms, 1.0 + 4.0 * final_test["success_rate"].get<double>()) << "every success ends in room 5 of 5";
  EXPECT_LE(rooms, 5.0);

  // irvic-evaluate on the finished run reproduces the final and best tests.
  for (const std::string which : {"final", "best"}) {
    const std::string out = run_dir + "/evaluate-" + which + ".json";
    Process evaluate({bin + "/irvic-evaluate", "--run-dir", run_dir, "--parameters", which}, out);
    ASSERT_EQ(evaluate.wait(60), 0) << read_text(out);
    const auto again = nlohmann::json::parse(read_text(out));
    const auto& logged = e[which]["test"];
    EXPECT_NEAR(again["success_rate"].get<double>(), logged["success_rate"].get<double>(), 1e-5) << which;
    EXPECT_NEAR(again["average_return"].get<double>(), logged["average_return"].get<double>(), 1e-3) << which;
    EXPECT_NEAR(again["rooms_reached"].get<double>(), logged["rooms_reached"].get<double>(), 1e-4) << which;
  }
  // Every validation's parameters on the test layouts, in order: the best's and
  // the last (the final parameters: the last validation is at the end) score
  // as the logged tests.
  const std::string curve = run_dir + "/evaluate-validated.jsonl";
  Process validated({bin + "/irvic-evaluate", "--run-dir", run_dir, "--parameters", "validated"}, curve);
  ASSERT_EQ(validated.wait(300), 0) << read_text(curve);
  std::vector<nlohmann::json> points;
  std::istringstream lines(read_text(curve));
  for (std::string line; std::getline(lines, line);) points.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(points.size(), 20u) << read_text(curve);
  for (size_t i = 1; i < points.size(); ++i) EXPECT_GT(points[i]["env_steps"], points[i - 1]["env_steps"]);
  for (const auto& p : points) {
    if (p["env_steps"] == e["best"]["env_steps"]) {
      EXPECT_NEAR(p["rooms_reached"].get<double>(), e["best"]["test"]["rooms_reached"].get<double>(), 1e-4);
    }
  }
  EXPECT_NEAR(points.back()["rooms_reached"].get<double>(), final_test["rooms_reached"].get<double>(), 1e-4);
  EXPECT_NEAR(points.back()["success_rate"].get<double>(), final_test["success_rate"].get<double>(), 1e-5);
  // --layout-seeds with the test split's own seeds (2^41 + 0..255) scores as the final test.
  const std::string listed = run_dir + "/evaluate-listed.json";
  Process evaluate({bin + "/irvic-evaluate", "--run-dir", run_dir, "--layout-seeds", "2199023255552-2199023255807"},
                   listed);
  ASSERT_EQ(evaluate.wait(60), 0) << read_text(listed);
  const auto again = nlohmann::json::parse(read_text(listed));
  EXPECT_EQ(again["episodes"].get<int>(), 256);
  EXPECT_NEAR(again["success_rate"].get<double>(), final_test["success_rate"].get<double>(), 1e-5);
  EXPECT_NEAR(again["rooms_reached"].get<double>(), final_test["rooms_reached"].get<double>(), 1e-4);
  fs::remove_all(run_dir);
}
