// An actor the run can never use exits with kExitRefused (launchers do not
// restart it) instead of failing, restarting or waiting for ever.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>
#include <vector>

#include <unistd.h>

#include "actor/actor.h"
#include "common/config/run_config.h"
#include "learner/learner.h"

using namespace irvic;

namespace {

// A real learner in a thread on an inproc endpoint, and one actor against it.
// The actor is stopped after 30 s so that a missing refusal fails the test
// (exit 0) instead of hanging it.
int actor_exit_status(const std::string& name, const std::vector<std::string>& overrides, int actor_envs) {
  const std::string run_dir =
      (std::filesystem::temp_directory_path() / ("irvic_" + name + "_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(run_dir);
  learner::LearnerOptions opt;
  opt.config = config::parse_run_config(
      "env { name: 'MultiRoom-N2-S4-V3' } runtime { learner_url: 'inproc://" + name + "' }", "test");
  for (const auto& o : overrides) config::apply_override(opt.config, o);
  std::atomic<bool> learner_stop{false}, actor_stop{false};
  opt.run_dir = run_dir;
  opt.stop = &learner_stop;
  opt.progress = false;
  learner::Learner l(opt);
  actor::ActorOptions a;
  a.learner_url = l.start();
  a.num_envs = actor_envs;
  a.stop = &actor_stop;
  std::thread learner_thread([&] { l.run(); });
  std::atomic<bool> done{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 300 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    actor_stop = true;
  });
  const int status = actor::Actor(a).run();
  done = true;
  watchdog.join();
  learner_stop = true;
  learner_thread.join();
  std::filesystem::remove_all(run_dir);
  return status;
}

}  // namespace

TEST(ActorRefusal, AnActorWithMoreEnvsThanTheLearnerTakesExitsAsRefused) {
  EXPECT_EQ(actor_exit_status("refused-envs", {}, config::kMaxEnvsPerActor + 1), actor::kExitRefused);
}

TEST(ActorRefusal, AnActorWhoseRolloutsExceedTheMessageLimitExitsAsRefused) {
  // The run's own actors (1 env) fit 64 KiB; this one's 256 envs do not.
  EXPECT_EQ(actor_exit_status("refused-size", {"runtime.envs_per_actor=1", "runtime.max_message_bytes=65536"}, 256),
            actor::kExitRefused);
}
