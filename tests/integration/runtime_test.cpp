// The runtime end to end with real processes: learning over TCP with two
// actor processes and in embedded inproc mode, an actor killed mid-run, the
// learner killed and restarted, deploy/launch.sh with irvic-stats, and CURVE
// authentication.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <set>

#include "tests/integration/process.h"

namespace fs = std::filesystem;
using irvic::testing::Process;
using irvic::testing::read_text;

namespace {

const std::string kBin = IRVIC_BIN_DIR;
const std::string kSource = IRVIC_SOURCE_DIR;
const std::string kConfig = kSource + "/configs/goal_multiroom_n2s4.pbtxt";

struct MetricRows {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
};

MetricRows read_metrics(const std::string& run_dir) {
  MetricRows m;
  std::stringstream in(read_text(run_dir + "/metrics.csv"));
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) m.columns.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(c.empty() ? NAN : std::stod(c));
    m.rows.push_back(row);
  }
  return m;
}

// The median training success rate over the last 40% of the run: robust to
// the brief collapses A2C has, strict about having learned.
double late_median_success(const std::string& run_dir, double total_steps) {
  const MetricRows m = read_metrics(run_dir);
  const int steps = m.column("env_steps"), success = m.column("success_rate");
  std::vector<double> late;
  for (const auto& r : m.rows) {
    if (r.size() > static_cast<size_t>(success) && r[steps] >= 0.6 * total_steps && std::isfinite(r[success])) {
      late.push_back(r[success]);
    }
  }
  if (late.empty()) return 0.0;
  std::sort(late.begin(), late.end());
  return late[late.size() / 2];
}

uint64_t last_version(const std::string& run_dir) {
  const MetricRows m = read_metrics(run_dir);
  if (m.rows.empty()) return 0;
  return static_cast<uint64_t>(m.rows.back()[m.column("version")]);
}

bool wait_for(const std::function<bool()>& ready, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The learner's shared-memory segments still in /dev/shm for this run dir's run.
int segments_left(const std::string& run_dir) {
  std::string run_id = read_text(run_dir + "/run_id");
  run_id.erase(run_id.find_last_not_of("\n") + 1);
  int n = 0;
  for (const auto& e : fs::directory_iterator("/dev/shm")) n += e.path().filename().string().rfind("irvic-" + run_id, 0) == 0;
  return n;
}

nlohmann::json stats_json(const std::string& url, const std::string& run_dir) {
  const std::string out = run_dir + "/stats.json";
  fs::remove(out);  // Process appends
  Process stats({kBin + "/irvic-stats", url, "--once", "--json"}, out);
  EXPECT_EQ(stats.wait(20), 0);
  return nlohmann::json::parse(read_text(out));
}

class RuntimeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    run_dir_ = (fs::temp_directory_path() /
                ("irvic_it_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                 std::to_string(::getpid())))
                   .string();
    fs::remove_all(run_dir_);
    fs::create_directories(run_dir_);
    port_ = irvic::testing::free_port_pair();
    url_ = "tcp://127.0.0.1:" + std::to_string(port_);
    // launch.sh runs this build's binaries, not <source>/build/bin's.
    ::setenv("IRVIC_BIN", kBin.c_str(), 1);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(run_dir_);
  }

  std::unique_ptr<Process> learner(const std::vector<std::string>& extra, const std::string& log = "learner.log") {
    std::vector<std::string> argv = {kBin + "/irvic-learner", "--config", kConfig, "--run-dir", run_dir_,
                                     "--set", "runtime.learner_url=" + url_, "--quiet"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(argv, run_dir_ + "/" + log);
  }
  std::unique_ptr<Process> actor(int id, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {kBin + "/irvic-actor", "--learner", url_, "--actor-id", std::to_string(id)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(argv, run_dir_ + "/actor-" + std::to_string(id) + ".log");
  }

  std::string run_dir_, url_;
  int port_ = 0;
};

}  // namespace

// With max_policy_lag 0, fixed actor ids and min_actors = 2, a run is a
// function of its seed: two actor processes over TCP and two actor threads
// over inproc train the very same network, update for update, whether an
// actor takes its parameters from the learner's shared memory (actor 1 and
// both threads) or over the socket (actor 0).
TEST_F(RuntimeTest, TwoActorProcessesOverTcpLearnTheGoalTaskAndEmbeddedModeLearnsTheSame) {
  const std::vector<std::string> run = {"--set", "runtime.total_env_steps=500000", "--set", "runtime.min_actors=2",
                                        "--set", "seed=1"};
  auto l = learner(run);
  auto a1 = actor(1);  // joins first: the order must not matter
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto a0 = actor(0, {"--no-shared-memory"});
  ASSERT_TRUE(wait_for([&] { return last_version(run_dir_) >= 50; }, 120)) << read_text(run_dir_ + "/learner.log");
  const auto s = stats_json(url_, run_dir_);
  ASSERT_EQ(s["actors"].size(), 2u) << s.dump();
  for (const auto& a : s["actors"]) EXPECT_GT(a["steps_per_s_10s"].get<double>(), 0.0) << s.dump();
  EXPECT_EQ(s["actors"][0]["parameters_via"], "socket") << s.dump();
  EXPECT_EQ(s["actors"][1]["parameters_via"], "shared_memory") << s.dump();
  EXPECT_EQ(segments_left(run_dir_), 1);
  ASSERT_EQ(l->wait(300), 0) << read_text(run_dir_ + "/learner.log");
  EXPECT_EQ(a0->wait(20), 0) << "actors exit when the learner ends the run";
  EXPECT_EQ(a1->wait(20), 0);
  EXPECT_EQ(segments_left(run_dir_), 0) << "the learner removes its segment when it ends";
  EXPECT_GE(late_median_success(run_dir_, 500000), 0.8);

  const std::string embedded_dir = run_dir_ + "/embedded";
  std::vector<std::string> argv = {kBin + "/irvic-learner", "--config", kConfig, "--run-dir", embedded_dir, "--set",
                                   "runtime.learner_url=inproc://embedded", "--embedded-actors", "2", "--quiet"};
  argv.insert(argv.end(), run.begin(), run.end());
  Process embedded(argv, run_dir_ + "/embedded.log");
  ASSERT_EQ(embedded.wait(300), 0) << read_text(run_dir_ + "/embedded.log");
  EXPECT_GE(late_median_success(embedded_dir, 500000), 0.8);

  const MetricRows tcp = read_metrics(run_dir_), inproc = read_metrics(embedded_dir);
  ASSERT_EQ(tcp.rows.size(), inproc.rows.size());
  for (const char* column : {"env_steps", "policy_loss", "value_loss", "entropy", "grad_norm"}) {
    const int c = tcp.column(column);
    ASSERT_GE(c, 0) << column;
    for (size_t i = 0; i < tcp.rows.size(); ++i) {
      ASSERT_EQ(tcp.rows[i][c], inproc.rows[i][c]) << column << " differs at update " << i + 1;
    }
  }
}

TEST_F(RuntimeTest, ActorKilledWithSigkillMidRunAndTheRunStillFinishes) {
  auto l = learner({"--set", "runtime.total_env_steps=200000", "--set", "runtime.actor_timeout_s=3"});
  // Actor 1 first, and in the run before actor 0 starts: once, under load,
  // it was still starting when actor 0 alone had trained to the end.
  auto a1 = actor(1);
  ASSERT_TRUE(wait_for([&] { return read_text(run_dir_ + "/learner.log").find("actor 1 joined") != std::string::npos; },
                       60));
  auto a0 = actor(0);
  ASSERT_TRUE(wait_for([&] { return last_version(run_dir_) >= 50; }, 120));
  a1->signal(SIGKILL);
  EXPECT_EQ(a1->wait(10), 128 + SIGKILL);
  ASSERT_EQ(l->wait(240), 0) << read_text(run_dir_ + "/learner.log");
  const std::string log = read_text(run_dir_ + "/learner.log");
  EXPECT_NE(log.find("actor 1 timed out"), std::string::npos) << log;
  EXPECT_NE(log.find("the step budget is reached"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(run_dir_ + "/done.json")) << "a finished run is marked done";
}

TEST_F(RuntimeTest, LearnerKilledAndRestartedResumesAtItsSavedVersionAndFinishes) {
  // A checkpoint every second (the run takes a few): the first right after the first update.
  // Validations every 20k env steps, so the resume has evaluations to keep and to cut.
  const std::vector<std::string> opts = {"--set", "runtime.total_env_steps=250000", "--set",
                                         "runtime.checkpoint_interval_s=1", "--set",
                                         "evaluation.interval_env_steps=20000", "--set", "evaluation.episodes=16"};
  auto l = learner(opts);
  auto a0 = actor(0);
  auto a1 = actor(1);
  const std::string ckpts = run_dir_ + "/checkpoints";
  auto latest_checkpoint = [&]() -> uint64_t {
    uint64_t best = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(ckpts, ec)) {
      std::smatch m;
      const std::string name = e.path().filename().string();
      if (std::regex_match(name, m, std::regex(R"(ckpt-(\d+)\.pb)"))) best = std::max<uint64_t>(best, std::stoull(m[1]));
    }
    return best;
  };
  ASSERT_TRUE(wait_for([&] { return latest_checkpoint() >= 1; }, 60));
  EXPECT_EQ(latest_checkpoint(), 1u) << "the first checkpoint comes right after the first update";
  ASSERT_TRUE(wait_for([&] { return latest_checkpoint() >= 100; }, 120));
  // Killed just after a validation is written, most likely before the next
  // checkpoint (one a second, a validation every ~0.3 s): the resume redoes it.
  auto validations = [&] { return occurrences(read_text(run_dir_ + "/evaluation.csv"), ",validation,"); };
  const size_t validated_before = validations();
  for (int i = 0; i < 6000 && validations() == validated_before; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  l->signal(SIGKILL);
  ASSERT_EQ(l->wait(10), 128 + SIGKILL);
  const uint64_t saved = latest_checkpoint();
  ASSERT_GE(saved, 100u);

  auto again = learner(opts, "learner-restarted.log");
  ASSERT_EQ(again->wait(240), 0) << read_text(run_dir_ + "/learner-restarted.log");
  const std::string log = read_text(run_dir_ + "/learner-restarted.log");
  EXPECT_NE(log.find("version " + std::to_string(saved) + ","), std::string::npos) << log;
  EXPECT_NE(log.find("the step budget is reached"), std::string::npos) << log;
  EXPECT_GE(nlohmann::json::parse(read_text(run_dir_ + "/done.json")).at("env_steps").get<uint64_t>(), 250000u)
      << "done.json after the resumed run's budget";
  EXPECT_NE(log.find("removed 1 shared-memory segment(s) left by earlier learners"), std::string::npos)
      << "the killed learner's segment is cleaned up: " << log;
  EXPECT_EQ(a0->wait(20), 0) << "the actors survived the learner restart and were told to exit";
  EXPECT_EQ(a1->wait(20), 0);
  const std::string actor_log = read_text(run_dir_ + "/actor-0.log");
  // Once per welcome: the first learner's, then the restarted one's (a
  // repeated hello may bring one more).
  EXPECT_GE(occurrences(actor_log, "parameters from the learner's shared memory"), 2u)
      << "the actor opened the new learner's segment: " << actor_log;
  EXPECT_EQ(actor_log.find("parameters over the socket"), std::string::npos) << actor_log;
  // The metrics continue from the saved version.
  const MetricRows m = read_metrics(run_dir_);
  bool resumed_row = false;
  for (const auto& r : m.rows) resumed_row = resumed_row || r[m.column("version")] == static_cast<double>(saved + 1);
  EXPECT_TRUE(resumed_row);
  // The rows the killed learner wrote after its checkpoint were cut on resume.
  std::set<double> seen;
  size_t repeated = 0;
  for (const auto& r : m.rows) repeated += seen.insert(r[m.column("version")]).second ? 0 : 1;
  EXPECT_EQ(repeated, 0u) << "every version once in metrics.csv across the kill";
  // Every validation step once in evaluation.csv, in order: the ones after the
  // checkpoint were cut and done again.
  std::vector<uint64_t> validated;
  std::istringstream evaluations(read_text(run_dir_ + "/evaluation.csv"));
  std::string row;
  std::getline(evaluations, row);  // header
  while (std::getline(evaluations, row)) {
    if (row.find(",validation,") != std::string::npos) validated.push_back(std::stoull(row.substr(0, row.find(','))));
  }
  EXPECT_EQ(validated.size(), 250000u / 20000u) << read_text(run_dir_ + "/evaluation.csv");
  EXPECT_TRUE(std::is_sorted(validated.begin(), validated.end()) &&
              std::adjacent_find(validated.begin(), validated.end()) == validated.end())
      << read_text(run_dir_ + "/evaluation.csv");
  // The resume is on record, from the checkpoint it loaded.
  const std::string resumes = read_text(run_dir_ + "/resumes.jsonl");
  ASSERT_EQ(occurrences(resumes, "\n"), 1u) << resumes;
  EXPECT_EQ(nlohmann::json::parse(resumes).at("version").get<uint64_t>(), saved) << resumes;
}

// The same actor killed 6 times, each soon after it rejoined: an actor that
// joined and was then killed is restarted however often (launch.sh gives up
// only on one that fails at once).
TEST_F(RuntimeTest, LaunchScriptLearnsShowsBothActorsAndRestartsAnActorKilledAgainAndAgain) {
  Process launch({"/bin/bash", kSource + "/deploy/launch.sh", kConfig, "--actors", "2", "--run-dir", run_dir_, "--url",
                  url_, "--set", "runtime.total_env_steps=1000000"},
                 run_dir_ + "/launch.log");
  ASSERT_TRUE(wait_for([&] { return fs::exists(run_dir_ + "/metrics.csv") && last_version(run_dir_) >= 50; }, 120))
      << read_text(run_dir_ + "/launch.log");
  const auto s = stats_json(url_, run_dir_);
  ASSERT_EQ(s["actors"].size(), 2u) << s.dump();
  for (const auto& a : s["actors"]) EXPECT_GT(a["steps_per_s_10s"].get<double>(), 0.0) << s.dump();
  // Actor 0's pid once that incarnation has sent a rollout (so it joined), else 0.
  const auto training_actor_0 = [&] {
    const auto stats = stats_json(url_, run_dir_);
    for (const auto& a : stats["actors"]) {
      if (a["id"].get<int>() == 0 && a["rollouts"].get<int>() > 0) return a["pid"].get<int>();
    }
    return 0;
  };
  int victim = 0;
  for (int kills = 0; kills < 6; ++kills) {
    const int previous = victim;
    ASSERT_TRUE(wait_for([&] { return (victim = training_actor_0()) > 0 && victim != previous; }, 30))
        << "kill " << kills << ": actor 0 is back and training";
    ::kill(victim, SIGKILL);
  }
  ASSERT_EQ(launch.wait(300), 0) << read_text(run_dir_ + "/launch.log");
  const std::string log = read_text(run_dir_ + "/launch.log");
  EXPECT_GE(occurrences(log, "actor 0 died (exit 137); restarting it"), 6u) << log;
  EXPECT_EQ(log.find("not restarting it"), std::string::npos) << log;
  // It learned through the kills. Not the late median: this smoke config can
  // collapse after solving (no advantage normalization or entropy loss), and
  // the kills make each run's trajectory differ.
  const MetricRows m = read_metrics(run_dir_);
  double best = 0.0;
  for (const auto& r : m.rows) best = std::max(best, r[m.column("success_rate")]);
  EXPECT_GE(best, 0.8);
}

// Configs that pass parsing but could never train stop launch.sh at once with
// the field to change, instead of restarting refused actors for ever or
// waiting for rollouts that are all dropped.
TEST_F(RuntimeTest, LaunchScriptStopsAtOnceOnAConfigThatCouldNeverTrain) {
  for (const std::string field : {"runtime.envs_per_actor=5000", "runtime.max_message_bytes=1024"}) {
    fs::remove_all(run_dir_);
    fs::create_directories(run_dir_);
    Process launch({"/bin/bash", kSource + "/deploy/launch.sh", kConfig, "--actors", "2", "--run-dir", run_dir_,
                    "--url", url_, "--set", field},
                   run_dir_ + "/launch.log");
    EXPECT_GT(launch.wait(60), 0) << field << " (-1: still running after 60 s)";
    const std::string log = read_text(run_dir_ + "/launch.log");
    EXPECT_NE(log.find(field.substr(0, field.find('='))), std::string::npos) << field << ": " << log;
    EXPECT_EQ(log.find("restarting it"), std::string::npos) << field << ": " << log;
  }
}

// An actor that fails the same way at once is not restarted for ever: here
// the learner's allow list lacks the launcher's own actor key, so every actor
// is refused at the handshake; launch.sh gives up on each after 5 quick
// failures, stops the learner and exits 3.
TEST_F(RuntimeTest, LaunchScriptGivesUpOnActorsThatFailAtOnceAndStops) {
  const std::string keys = run_dir_ + "/keys";
  fs::create_directories(keys + "/allowed");
  for (const std::string name : {"learner", "local"}) {
    Process keygen({kBin + "/irvic-keygen", keys + "/" + name}, run_dir_ + "/keygen.log");
    ASSERT_EQ(keygen.wait(10), 0) << read_text(run_dir_ + "/keygen.log");
  }
  Process launch({"/bin/bash", kSource + "/deploy/launch.sh", kConfig, "--actors", "2", "--run-dir", run_dir_, "--url",
                  url_, "--curve", keys},
                 run_dir_ + "/launch.log");
  EXPECT_EQ(launch.wait(120), 3) << read_text(run_dir_ + "/launch.log");
  const std::string log = read_text(run_dir_ + "/launch.log");
  EXPECT_NE(log.find("failed 5 times in a row"), std::string::npos) << log;
  EXPECT_NE(log.find("no actor is left"), std::string::npos) << log;
}

// Multi-host runs authenticate with CURVE: launch.sh --curve makes the keys,
// its actors get in; an actor or irvic-stats with a key the learner does not
// list, or with no key at all, is refused with a message saying why, and the
// learner counts the refusals.
TEST_F(RuntimeTest, LaunchScriptWithCurveAdmitsItsActorsAndRefusesOthersWithAReason) {
  const std::string keys = run_dir_ + "/keys";
  Process launch({"/bin/bash", kSource + "/deploy/launch.sh", kConfig, "--actors", "2", "--run-dir", run_dir_, "--url",
                  url_, "--curve", keys, "--set", "runtime.total_env_steps=300000"},
                 run_dir_ + "/launch.log");
  ASSERT_TRUE(wait_for([&] { return fs::exists(run_dir_ + "/metrics.csv") && last_version(run_dir_) >= 20; }, 120))
      << read_text(run_dir_ + "/launch.log");

  Process keygen({kBin + "/irvic-keygen", run_dir_ + "/stranger"}, run_dir_ + "/keygen.log");
  ASSERT_EQ(keygen.wait(10), 0) << read_text(run_dir_ + "/keygen.log");
  Process stranger({kBin + "/irvic-actor", "--learner", url_, "--curve-key", run_dir_ + "/stranger.key",
                    "--learner-key", keys + "/learner.pub"},
                   run_dir_ + "/stranger.log");
  Process plain({kBin + "/irvic-actor", "--learner", url_}, run_dir_ + "/plain.log");
  EXPECT_EQ(stranger.wait(20), 1);
  EXPECT_NE(read_text(run_dir_ + "/stranger.log").find("CURVE key was refused"), std::string::npos)
      << read_text(run_dir_ + "/stranger.log");
  EXPECT_EQ(plain.wait(20), 1);
  EXPECT_NE(read_text(run_dir_ + "/plain.log").find("CURVE"), std::string::npos)
      << read_text(run_dir_ + "/plain.log");

  Process refused_stats({kBin + "/irvic-stats", url_, "--once", "--json", "--curve-key", run_dir_ + "/stranger.key",
                         "--learner-key", keys + "/learner.pub"},
                        run_dir_ + "/refused_stats.log");
  EXPECT_EQ(refused_stats.wait(20), 1);
  const std::string out = run_dir_ + "/stats.json";
  Process stats({kBin + "/irvic-stats", url_, "--once", "--json", "--curve-key", keys + "/local.key", "--learner-key",
                 keys + "/learner.pub"},
                out);
  ASSERT_EQ(stats.wait(20), 0) << read_text(out);
  const auto s = nlohmann::json::parse(read_text(out));
  EXPECT_EQ(s["actors"].size(), 2u) << s.dump();
  EXPECT_GE(s["rejected"].value("unauthorized_key", 0), 2) << s.dump();
  EXPECT_GE(s["rejected"].value("failed_handshake", 0), 1) << s.dump();

  ASSERT_EQ(launch.wait(300), 0) << read_text(run_dir_ + "/launch.log");
  EXPECT_GE(last_version(run_dir_), 900u) << "the run reached its budget";
}

// runtime.checkpoint_interval_updates: a checkpoint every N updates besides
// the timed ones, so a kill redoes at most N updates.
TEST_F(RuntimeTest, ACheckpointIntervalInUpdatesWritesOneEveryNUpdates) {
  const std::string dir = run_dir_ + "/every-40";
  Process l({kBin + "/irvic-learner", "--config", kConfig, "--run-dir", dir, "--set",
             "runtime.learner_url=inproc://every-40", "--embedded-actors", "2", "--set", "runtime.min_actors=2",
             "--set", "runtime.total_env_steps=60000", "--set", "runtime.checkpoint_interval_updates=40", "--set",
             "runtime.checkpoint_interval_s=3600", "--set", "runtime.keep_checkpoints=1000", "--quiet"},
            run_dir_ + "/every-40.log");
  ASSERT_EQ(l.wait(240), 0) << read_text(run_dir_ + "/every-40.log");
  std::vector<uint64_t> versions;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, std::regex(R"(ckpt-(\d+)\.pb)"))) versions.push_back(std::stoull(m[1]));
  }
  std::sort(versions.begin(), versions.end());
  ASSERT_GE(versions.size(), 4u);
  EXPECT_EQ(versions[0], 1u) << "the first checkpoint comes right after the first update";
  for (size_t i = 1; i + 1 < versions.size(); ++i) EXPECT_EQ(versions[i], 40 * i) << "checkpoint " << i;
}

// Two data-parallel learner processes (Gloo over loopback), each with one
// actor of 32 envs: rank 0 alone writes metrics and checkpoints, whose batches
// hold both ranks' 64 envs and whose env steps count both; a restart of both
// resumes rank 1 from rank 0's checkpoint; a signal to one rank stops both,
// and rank 0 checkpoints where they stopped.
TEST_F(RuntimeTest, TwoDataParallelLearnersTrainAsOneRunResumeFromRankZeroAndStopTogether) {
  const int store_port = irvic::testing::free_port_pair();
  auto rank = [&](int r, uint64_t total_env_steps, const std::string& log) {
    const std::string dir = run_dir_ + "/rank" + std::to_string(r);
    return std::make_unique<Process>(
        std::vector<std::string>{kBin + "/irvic-learner", "--config", kConfig, "--run-dir", dir, "--quiet",
                                 "--embedded-actors", "1", "--set", "a2c.batch_envs=32", "--set",
                                 "runtime.learner_url=inproc://rank" + std::to_string(r), "--set",
                                 "runtime.total_env_steps=" + std::to_string(total_env_steps), "--set",
                                 "runtime.data_parallel.world_size=2", "--set",
                                 "runtime.data_parallel.rank=" + std::to_string(r), "--set",
                                 "runtime.data_parallel.store_address=127.0.0.1:" + std::to_string(store_port)},
        run_dir_ + "/" + log);
  };
  const std::string rank0 = run_dir_ + "/rank0", rank1 = run_dir_ + "/rank1";
  {
    auto r0 = rank(0, 32000, "rank0.log");
    auto r1 = rank(1, 32000, "rank1.log");
    ASSERT_EQ(r0->wait(120), 0) << read_text(run_dir_ + "/rank0.log");
    ASSERT_EQ(r1->wait(30), 0) << read_text(run_dir_ + "/rank1.log");
  }
  MetricRows m = read_metrics(rank0);
  ASSERT_EQ(m.rows.size(), 100u) << "32000 steps of 64 envs x 5 steps";
  EXPECT_EQ(m.rows.back()[m.column("env_steps")], 32000);
  for (const auto& r : m.rows) EXPECT_EQ(r[m.column("batch_envs")], 64);
  EXPECT_EQ(nlohmann::json::parse(read_text(rank0 + "/done.json")).at("env_steps").get<uint64_t>(), 32000u);
  EXPECT_FALSE(fs::exists(rank1 + "/metrics.csv")) << "rank 1 writes no metrics";
  EXPECT_FALSE(fs::exists(rank1 + "/checkpoints")) << "rank 1 writes no checkpoints";

  {
    auto r0 = rank(0, 48000, "rank0-resumed.log");
    auto r1 = rank(1, 48000, "rank1-resumed.log");
    ASSERT_EQ(r0->wait(120), 0) << read_text(run_dir_ + "/rank0-resumed.log");
    ASSERT_EQ(r1->wait(30), 0) << read_text(run_dir_ + "/rank1-resumed.log");
  }
  EXPECT_NE(read_text(run_dir_ + "/rank1-resumed.log").find("starts from rank 0's state: version 100, 32000 env steps"),
            std::string::npos)
      << read_text(run_dir_ + "/rank1-resumed.log");
  m = read_metrics(rank0);
  ASSERT_EQ(m.rows.size(), 150u);
  EXPECT_EQ(m.rows[100][m.column("version")], 101);
  EXPECT_EQ(m.rows.back()[m.column("env_steps")], 48000);

  {
    auto r0 = rank(0, 100000000, "rank0-stopped.log");
    auto r1 = rank(1, 100000000, "rank1-stopped.log");
    ASSERT_TRUE(wait_for([&] { return last_version(rank0) >= 200; }, 120));
    r1->signal(SIGINT);
    EXPECT_EQ(r1->wait(30), 0) << read_text(run_dir_ + "/rank1-stopped.log");
    EXPECT_EQ(r0->wait(30), 0) << read_text(run_dir_ + "/rank0-stopped.log");
  }
  const std::string log0 = read_text(run_dir_ + "/rank0-stopped.log");
  EXPECT_NE(log0.find("a learner of the data-parallel run was stopped"), std::string::npos) << log0;
  EXPECT_NE(log0.find("checkpoint v" + std::to_string(last_version(rank0))), std::string::npos)
      << "rank 0 checkpoints the version both stopped at: " << log0;

  // Rank 1 killed: rank 0 fails with the cause, after a checkpoint of the
  // last update it counted.
  const uint64_t before = last_version(rank0);
  {
    auto r0 = rank(0, 100000000, "rank0-lost.log");
    auto r1 = rank(1, 100000000, "rank1-lost.log");
    ASSERT_TRUE(wait_for([&] { return last_version(rank0) >= before + 100; }, 120));
    r1->signal(SIGKILL);
    EXPECT_EQ(r0->wait(60), 1) << read_text(run_dir_ + "/rank0-lost.log");
  }
  const std::string lost = read_text(run_dir_ + "/rank0-lost.log");
  EXPECT_NE(lost.find("another learner died or stalled"), std::string::npos) << lost;
  const uint64_t counted = last_version(rank0);
  EXPECT_TRUE(lost.find("checkpoint v" + std::to_string(counted) + " ") != std::string::npos ||
              lost.find("checkpoint v" + std::to_string(counted + 1) + " ") != std::string::npos)
      << "the checkpoint holds the last update rank 0 counted (v" << counted
      << ", or the next if only its metrics row was lost): " << lost;
}

// deploy/launch_data_parallel.sh: two ranks of one actor each on this machine
// as one run (rank 0's metrics over both ranks' 64 envs), and its refusals.
TEST_F(RuntimeTest, DataParallelLaunchScriptRunsTwoRanksAsOneRun) {
  const std::string script = kSource + "/deploy/launch_data_parallel.sh";
  const std::string port = std::to_string(port_);
  Process refused({"/bin/bash", script, kConfig, "--learners", "1", "--actors", "1"}, run_dir_ + "/refused.log");
  EXPECT_EQ(refused.wait(30), 2);
  EXPECT_NE(read_text(run_dir_ + "/refused.log").find("--learners needs a number >= 2"), std::string::npos);
  Process odd({"/bin/bash", script, kConfig, "--learners", "2", "--actors", "1", "--set", "a2c.batch_envs=33"},
              run_dir_ + "/odd.log");
  EXPECT_EQ(odd.wait(30), 2);
  EXPECT_NE(read_text(run_dir_ + "/odd.log").find("does not split into 2 equal parts"), std::string::npos);

  const std::string dir = run_dir_ + "/dp";
  Process run({"/bin/bash", script, kConfig, "--learners", "2", "--actors", "1", "--run-dir", dir, "--port", port,
               "--set", "runtime.total_env_steps=32000"},
              run_dir_ + "/launch.log");
  ASSERT_EQ(run.wait(180), 0) << read_text(run_dir_ + "/launch.log");
  const MetricRows m = read_metrics(dir + "/rank-0");
  ASSERT_EQ(m.rows.size(), 100u);
  EXPECT_EQ(m.rows.back()[m.column("batch_envs")], 64);
  EXPECT_EQ(nlohmann::json::parse(read_text(dir + "/rank-0/done.json")).at("env_steps").get<uint64_t>(), 32000u);
  EXPECT_FALSE(fs::exists(dir + "/rank-1/metrics.csv"));
  EXPECT_NE(read_text(run_dir_ + "/launch.log").find("[rank 1] launch: done"), std::string::npos)
      << read_text(run_dir_ + "/launch.log");
}
