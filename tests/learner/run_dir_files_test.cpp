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
#include "learner/checkpoints.h"
#include "learner/learner.h"
#include "learner/metrics_log.h"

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
            "{\"version\": 1, \"loss\": 0.5}\n{\"version\": 2, \"loss\": 0.25}\n{\"version\": 3, \"loss\": 0.75}\n");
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
