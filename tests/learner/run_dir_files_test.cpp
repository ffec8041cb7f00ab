// What a learner keeps in its run dir survives the real world: one learner per
// run dir, checkpoints that a full disk cannot corrupt, metrics with every
// version once across resumes.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/config/run_config.h"
#include "learner/checkpoint_writer.h"
#include "learner/checkpoints.h"
#include "learner/learner.h"
#include "learner/metrics_log.h"
#include "learner/run_directory.h"

using namespace irvic;
namespace fs = std::filesystem;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string fresh_dir(const std::string& name) {
  const std::string d = (fs::temp_directory_path() / ("irvic_" + name + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

learner::LearnerOptions options(const std::string& run_dir, const std::string& url) {
  learner::LearnerOptions opt;
  opt.config = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' } runtime { learner_url: '" + url + "' }", "test");
  opt.run_dir = run_dir;
  opt.progress = false;
  return opt;
}

}  // namespace

TEST(RunDirLock, ASecondLearnerOnALiveRunIsRefusedAndLeavesItsEndpointAlone) {
  const std::string dir = fresh_dir("run_dir_lock");
  {
    learner::Learner first(options(dir, "inproc://lock-first"));
    const std::string endpoint = first.start();
    learner::Learner second(options(dir, "inproc://lock-second"));
    try {
      second.start();
      ADD_FAILURE() << "a second learner started on a live run dir";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("in use by another learner (pid " + std::to_string(::getpid())),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(read_file(dir + "/endpoint"), endpoint + "\n");
  }
  learner::Learner third(options(dir, "inproc://lock-third"));
  EXPECT_NO_THROW(third.start()) << "the lock goes with the learner that held it";
  fs::remove_all(dir);
}

TEST(Checkpoints, AFullDiskFailsWithItsCauseLeavesNoPartialFileAndKeepsTheLastGoodOne) {
  const std::string dir = fresh_dir("checkpoint_full_disk");
  wire::CheckpointData good;
  good.version = 1;
  good.model_signature = "test";
  good.parameters.assign(100, 0.5f);
  learner::write_checkpoint(dir, good, 3);

  // A file size limit stands in for a full disk: writes past it fail (EFBIG)
  // the way they do on ENOSPC.
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  wire::CheckpointData big = good;
  big.version = 2;
  big.parameters.assign(1 << 20, 0.25f);
  std::string error;
  try {
    learner::write_checkpoint(dir, big, 3);
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_NE(error.find(std::strerror(EFBIG)), std::string::npos) << "the cause in words: " << error;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "partial file left: " << e.path();
  }
  std::string path;
  const auto loaded = learner::load_latest_checkpoint(dir, &path);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->version, 1u);
  fs::remove_all(dir);
}

namespace {

wire::CheckpointData checkpoint_of_version(uint64_t version) {
  wire::CheckpointData d;
  d.version = version;
  d.model_signature = "test";
  d.parameters.assign(1000, static_cast<float>(version));
  d.rng_state = {1, 2, 3, 4};
  return d;
}

void corrupt(const std::string& path, const std::string& how) {
  std::string bytes = read_file(path);
  if (how == "truncated") bytes.resize(bytes.size() / 2);
  if (how == "zero-length") bytes.clear();
  if (how == "a flipped byte") bytes[bytes.size() - 100] = static_cast<char>(bytes[bytes.size() - 100] ^ 0x01);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace

TEST(Checkpoints, ATruncatedEmptyOrAlteredNewestCheckpointIsSkippedForThePreviousOne) {
  for (const std::string how : {"truncated", "zero-length", "a flipped byte"}) {
    const std::string dir = fresh_dir("checkpoint_corrupt");
    learner::write_checkpoint(dir, checkpoint_of_version(1), 3);
    const std::string newest = learner::write_checkpoint(dir, checkpoint_of_version(2), 3);
    corrupt(newest, how);
    std::string path;
    const auto loaded = learner::load_latest_checkpoint(dir, &path);
    ASSERT_TRUE(loaded.has_value()) << how;
    EXPECT_EQ(loaded->version, 1u) << how;
    EXPECT_EQ(loaded->parameters, checkpoint_of_version(1).parameters) << how;
    EXPECT_NE(path.find("ckpt-000000000001.pb"), std::string::npos) << how << ": " << path;
    fs::remove_all(dir);
  }
}

TEST(Checkpoints, ARunDirWhoseCheckpointsAreAllInvalidStopsTheLearnerNamingThem) {
  const std::string dir = fresh_dir("checkpoint_none_valid");
  const std::string only = learner::write_checkpoint(dir + "/checkpoints", checkpoint_of_version(3), 2);
  corrupt(only, "a flipped byte");
  learner::Learner l(options(dir, "inproc://none-valid"));
  try {
    l.start();
    ADD_FAILURE() << "the learner started from scratch over an invalid checkpoint";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no valid checkpoint"), std::string::npos) << what;
    EXPECT_NE(what.find("ckpt-000000000003.pb"), std::string::npos) << what;
    EXPECT_NE(what.find("checksum"), std::string::npos) << what;
  }
  EXPECT_TRUE(fs::exists(only)) << "the evidence stays";
  fs::remove_all(dir);
}

TEST(CheckpointWriter, WritesOffTheCallersThreadOneAtATimeAndFinishesOnDestruction) {
  const std::string dir = fresh_dir("checkpoint_writer");
  {
    learner::RunDirectory run_dir(dir);
    learner::CheckpointWriter writer(run_dir, 2);
    wire::CheckpointData first = checkpoint_of_version(1);
    first.parameters.assign(8 << 20, 1.0f);  // 32 MB: still being written when the second comes
    ASSERT_TRUE(writer.try_write(first));
    EXPECT_TRUE(first.parameters.empty()) << "the writer took the snapshot";
    wire::CheckpointData second = checkpoint_of_version(2);
    if (writer.busy()) {
      EXPECT_FALSE(writer.try_write(second)) << "one write in flight, none queued";
      EXPECT_EQ(second.parameters.size(), 1000u) << "a refused snapshot is left to the caller";
    }
    writer.wait_idle();
    EXPECT_FALSE(writer.busy());
    EXPECT_TRUE(fs::exists(dir + "/checkpoints/ckpt-000000000001.pb"));
    EXPECT_EQ(writer.write_now(checkpoint_of_version(4)), dir + "/checkpoints/ckpt-000000000004.pb");
    wire::CheckpointData last = checkpoint_of_version(5);
    ASSERT_TRUE(writer.try_write(last));
  }  // the destructor waits for version 5
  std::string path;
  const auto loaded = learner::load_latest_checkpoint(dir + "/checkpoints", &path);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->version, 5u);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) files += e.path().extension() == ".pb";
  EXPECT_EQ(files, 2) << "keep_checkpoints as before";
  fs::remove_all(dir);
}

TEST(MetricsLog, AResumeCutsTheRowsAfterItsCheckpointAndAPartialLine) {
  const std::string dir = fresh_dir("metrics_resume");
  std::ofstream(dir + "/metrics.csv") << "version,loss\n1,0.5\n2,0.25\n3,0.125\n4,0.0";
  std::ofstream(dir + "/metrics.jsonl") << "{\"version\": 1, \"loss\": 0.5}\n{\"version\": 2, \"loss\": 0.25}\n"
                                        << "{\"version\": 3, \"loss\": 0.125}\n{\"version\": 4, \"lo";
  {
    learner::MetricsLog log(dir, 2);
    EXPECT_EQ(log.dropped_rows(), 1u) << "row 3 (the partial row 4 is not a row)";
    log.append({{"version", 3}, {"loss", 0.75}});
    log.flush();
  }
  EXPECT_EQ(read_file(dir + "/metrics.csv"), "version,loss\n1,0.5\n2,0.25\n3,0.75\n");
  EXPECT_EQ(read_file(dir + "/metrics.jsonl"),
            "{\"version\": 1, \"loss\": 0.5}\n{\"version\": 2, \"loss\": 0.25}\n{\"version\":3,\"loss\":0.75}\n")
      << "the kept rows as they were (an older learner's spacing), the new one as nlohmann_json writes it";
  fs::remove_all(dir);
}

// done.json is the one marker of a finished run: a run started again short
// of its budget (say, with total_env_steps raised) is not finished any more.
TEST(RunDirDone, ALearnerStartedShortOfItsBudgetRemovesTheDoneMarker) {
  const std::string dir = fresh_dir("run_dir_done");
  std::ofstream(dir + "/done.json") << "{\"version\": 3, \"env_steps\": 960, \"elapsed_s\": 1.0}\n";
  learner::Learner l(options(dir, "inproc://done-marker"));
  l.start();
  EXPECT_FALSE(fs::exists(dir + "/done.json"));
  fs::remove_all(dir);
}

// Validated parameters (evaluation.keep_validated_parameters): every one kept,
// and a resume to version 2 removes those after it, which it validates again.
TEST(RunDirValidated, EveryOneIsKeptAndAResumeCutsThoseAfterIt) {
  const std::string dir = fresh_dir("run_dir_validated");
  {
    const learner::RunDirectory run(dir);
    for (uint64_t v = 1; v <= 3; ++v) {
      wire::CheckpointData d;
      d.version = v;
      d.env_steps = 100 * v;
      d.model_signature = "test";
      d.parameters = {static_cast<float>(v)};
      run.write_validated(d);
    }
    EXPECT_EQ(learner::load_checkpoints(dir + "/validated").size(), 3u);
    run.cut_validated_after(2);
  }
  const auto kept = learner::load_checkpoints(dir + "/validated");
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[1].second.env_steps, 200u);
  EXPECT_EQ(kept[1].second.parameters, std::vector<float>{2.0f});
  fs::remove_all(dir);
}
