// irvic-envcheck's per-file check: a real fixture passes; every kind of
// damage is reported as a failure that names the field, never a crash.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tools/envcheck/fixture_check.h"

using irvic::tools::check_fixture_file;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kFixture = std::string(IRVIC_FIXTURES_DIR) + "/MultiRoom-N2-S6_seed7_after_goal.json";

json load() {
  std::ifstream f(kFixture);
  return json::parse(f);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "irvic_envcheck_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string failure_of(const std::string& name, const json& doc) {
  const auto r = check_fixture_file(write_temp(name, doc.dump()));
  EXPECT_FALSE(r.passed);
  return r.failure;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace

TEST(EnvcheckTest, RealFixturePasses) {
  const auto r = check_fixture_file(kFixture);
  EXPECT_TRUE(r.passed) << r.failure;
  EXPECT_EQ(r.episodes, 1);
  EXPECT_EQ(r.steps, 16);
  EXPECT_EQ(r.generator_replays, 1);
}

TEST(EnvcheckTest, TruncatedFileIsMalformedJson) {
  std::ifstream f(kFixture);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto r = check_fixture_file(write_temp("truncated.json", text.substr(0, text.size() / 2)));
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(contains(r.failure, "not valid JSON")) << r.failure;
}

TEST(EnvcheckTest, MissingFileFails) {
  const auto r = check_fixture_file("/nonexistent/fixture.json");
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(contains(r.failure, "cannot open")) << r.failure;
}

TEST(EnvcheckTest, UnknownFormatIsNamed) {
  json doc = load();
  doc["format"] = "minigrid-conformance/9";
  EXPECT_TRUE(contains(failure_of("format.json", doc), "format: unknown format")) ;
}

TEST(EnvcheckTest, MissingFieldIsNamedWithItsPath) {
  json doc = load();
  doc["episodes"][0]["steps"][3].erase("reward");
  EXPECT_EQ(failure_of("missing.json", doc), "malformed: episodes[0].steps[3].reward: missing");
}

TEST(EnvcheckTest, WrongTypeIsNamedWithItsPath) {
  json doc = load();
  doc["episodes"][0]["steps"][2]["agent_dir"] = "south";
  EXPECT_EQ(failure_of("type.json", doc), "malformed: episodes[0].steps[2].agent_dir: expected an integer");
  doc = load();
  doc["episodes"][0]["steps"][2]["agent_dir"] = 9;
  EXPECT_TRUE(contains(failure_of("range.json", doc), "episodes[0].steps[2].agent_dir: value 9 outside [0, 3]"));
}

TEST(EnvcheckTest, RewardOffByOneUlpIsAMismatch) {
  json doc = load();
  auto& step = doc["episodes"][0]["steps"][7];
  ASSERT_EQ(step["reward"].get<double>(), 0.82);
  step["reward"] = std::nextafter(0.82, 1.0);
  EXPECT_TRUE(contains(failure_of("reward.json", doc), "mismatch: episodes[0].steps[7].reward"));
}

TEST(EnvcheckTest, ChangedObservationCellIsAMismatch) {
  json doc = load();
  doc["episodes"][0]["steps"][4]["observation"]["image"][0][0] = json::array({2, 5, 0});
  const std::string f = failure_of("obs.json", doc);
  EXPECT_TRUE(contains(f, "mismatch: episodes[0].steps[4].observation.image[0][0]") ||
              contains(f, "mismatch: episodes[0].steps[4].observation.image"))
      << f;
}

TEST(EnvcheckTest, ChangedDrawIsAMismatch) {
  json doc = load();
  auto& draw = doc["episodes"][0]["rng_draws"][1];  // the chain's corner x
  draw[2] = draw[2].get<int>() == 0 ? 1 : 0;
  EXPECT_TRUE(contains(failure_of("draw.json", doc), "mismatch: episodes[0]"));
}

TEST(EnvcheckTest, MissingGridChangeIsAMismatch) {
  json doc = load();
  bool removed = false;
  for (auto& s : doc["episodes"][0]["steps"]) {
    if (!s["grid_changes"].empty()) {
      s["grid_changes"] = json::array();
      removed = true;
      break;
    }
  }
  ASSERT_TRUE(removed) << "the fixture should open a door";
  EXPECT_TRUE(contains(failure_of("changes.json", doc), "grid_changes"));
}
