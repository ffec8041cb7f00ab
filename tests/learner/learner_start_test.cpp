// What a learner checks when it starts: a refused start leaves the run as it was; a config that can never work is refused.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "common/config/run_config.h"
#include "learner/learner.h"

using namespace irvic;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// override: a config::apply_override assignment ("" for none).
learner::LearnerOptions options(const std::string& run_dir, const std::string& override,
                                const std::atomic<bool>* stop) {
  learner::LearnerOptions opt;
  opt.config = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' } runtime { learner_url: 'inproc://learner-start' }", "test");
  if (!override.empty()) config::apply_override(opt.config, override);
  opt.run_dir = run_dir;
  opt.stop = stop;
  opt.progress = false;
  return opt;
}

}  // namespace

TEST(LearnerStart, ARefusedResumeLeavesTheRunsConfigAsItWas) {
  const std::string run_dir =
      (std::filesystem::temp_directory_path() / ("irvic_refused_resume_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(run_dir);
  const std::atomic<bool> stop{true};
  {
    learner::Learner first(options(run_dir, "", &stop));
    first.start();
    ASSERT_EQ(first.run(), 0);  // stopped at once; its checkpoint holds the hidden-128 model
  }
  const std::string before = read_file(run_dir + "/config.pbtxt");
  ASSERT_FALSE(before.empty());
  learner::Learner second(options(run_dir, "method.goal.hidden=64", &stop));
  EXPECT_THROW(second.start(), std::runtime_error);
  EXPECT_EQ(read_file(run_dir + "/config.pbtxt"), before)
      << "a start refused by the resume check must not rewrite config.pbtxt";
  std::filesystem::remove_all(run_dir);
}

TEST(LearnerStart, RefusesAMessageLimitThatNoRolloutFits) {
  const std::string run_dir =
      (std::filesystem::temp_directory_path() / ("irvic_small_limit_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(run_dir);
  const std::atomic<bool> stop{true};
  learner::Learner l(options(run_dir, "runtime.max_message_bytes=1024", &stop));
  try {
    l.start();
    ADD_FAILURE() << "a start whose rollouts cannot fit runtime.max_message_bytes must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("runtime.max_message_bytes"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(run_dir);
}
