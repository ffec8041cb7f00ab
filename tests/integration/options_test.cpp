// Option discovery end to end: VIC in a small room reaches at least 4
// options reliably, writes its transfer artifact, and the heatmap tool reads
// it. Each run is deterministic (max_policy_lag 0, min_actors 2, a fixed
// seed) on one machine.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/integration/process.h"

namespace fs = std::filesystem;
using irvic::testing::Process;
using irvic::testing::read_text;

namespace {
const std::string kBin = IRVIC_BIN_DIR;
const std::string kSource = IRVIC_SOURCE_DIR;
}  // namespace

TEST(OptionsTest, VicReachesAtLeastFourOptionsReliablyInASmallRoom) {
  // A seed reaches 4 options about 3 times in 4 (12 of 16 runs: seeds 1-8,
  // two builds whose float rounding differs), and which seeds do is not
  // portable between machines; the first of up to three seeds that does
  // passes, so the test fails about 1 time in 60 when VIC works and always
  // when it does not learn.
  const std::string run_dir = (fs::temp_directory_path() / ("irvic_vic_room_" + std::to_string(::getpid()))).string();
  nlohmann::json artifact;
  std::string tried;
  for (const int seed : {1, 2, 3}) {
    fs::remove_all(run_dir);
    fs::create_directories(run_dir);
    // The map path in the config is relative to the source tree.
    const fs::path cwd = fs::current_path();
    fs::current_path(kSource);
    Process learner({kBin + "/irvic-learner", "--config", kSource + "/configs/vic_room_smoke.pbtxt", "--run-dir",
                     run_dir, "--set", "runtime.learner_url=inproc://vic-room", "--set", "seed=" + std::to_string(seed),
                     "--embedded-actors", "2", "--quiet"},
                    run_dir + "/learner.log");
    const int rc = learner.wait(400);
    fs::current_path(cwd);
    ASSERT_EQ(rc, 0) << read_text(run_dir + "/learner.log");
    artifact = nlohmann::json::parse(read_text(run_dir + "/artifact/artifact.json"));
    tried += "seed " + std::to_string(seed) + ": " + artifact.dump() + "\n";
    if (artifact["method"]["options_reached"].get<double>() >= 4.0 &&
        artifact["method"]["empowerment"].get<double>() > std::log(4.0) * 0.7) {
      break;
    }
  }
  EXPECT_GE(artifact["method"]["options_reached"].get<double>(), 4.0) << tried;
  EXPECT_GT(artifact["method"]["empowerment"].get<double>(), std::log(4.0) * 0.7) << tried;

  const fs::path cwd = fs::current_path();
  fs::current_path(kSource);
  Process heatmap({kBin + "/irvic-heatmap", "--run-dir", run_dir, "--episodes", "256", "--empowerment-episodes", "256"}, run_dir + "/heatmap.log");
  const int heatmap_rc = heatmap.wait(120);
  fs::current_path(cwd);
  ASSERT_EQ(heatmap_rc, 0) << read_text(run_dir + "/heatmap.log");
  const auto h = nlohmann::json::parse(read_text(run_dir + "/heatmap.json"));
  EXPECT_EQ(h["K"].get<int>(), 8);
  // Its own 256 episodes against the run's batches: 0.02-0.03 nats apart on seeds 2-4.
  EXPECT_NEAR(h["empowerment"].get<double>(), artifact["method"]["empowerment"].get<double>(), 0.15)
      << "the heatmap tool measures what the run reached";
  ASSERT_EQ(h["value"].size(), 7u);
  double max_value = 0.0;
  for (const auto& row : h["value"]) {
    for (const auto& v : row) {
      if (!v.is_null()) max_value = std::max(max_value, v.get<double>());
    }
  }
  EXPECT_EQ(max_value, 1.0) << "the map is normalized to [0, 1]";
  fs::remove_all(run_dir);
}
