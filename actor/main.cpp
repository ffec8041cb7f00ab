// irvic-actor --learner URL [--envs M] [--actor-id K]
//   [--curve-key FILE --learner-key FILE]: runs M envs with batched inference
// and streams rollouts to the learner until it ends the run.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include "common/inference/blas_threads.h"
#include "common/system/allocator.h"

#include <atomic>
#include <csignal>

#include "actor/actor.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irvic actor: envs + batched inference, streaming rollouts to a learner"};
  irvic::actor::ActorOptions opt;
  app.add_option("--learner", opt.learner_url, "the learner's URL (tcp://host:port, ipc://path)")->required();
  app.add_option("--envs", opt.num_envs, "envs in this actor (default: the run config's runtime.envs_per_actor)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--actor-id", opt.actor_id, "stable id, so a restarted actor replaces its previous self");
  app.add_option("--run-id", opt.run_id, "join only this run");
  app.add_option("--give-up-after", opt.give_up_after_s, "exit with an error when no learner answers for this long (s)");
  app.add_flag("--no-shared-memory", [&opt](int64_t) { opt.shared_memory = false; },
               "take parameters over the socket even from a learner on this host");
  std::string curve_key, learner_key;
  app.add_option("--curve-key", curve_key, "this actor's CURVE key pair (a .key file from irvic-keygen)");
  app.add_option("--learner-key", learner_key, "the learner's CURVE public key (its .pub file)");
  CLI11_PARSE(app, argc, argv);

  irvic::system::keep_freed_memory_mapped();
  irvic::inference::use_single_blas_thread();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  opt.stop = &g_stop;
  try {
    opt.curve = irvic::net::client_curve_from_files(curve_key, learner_key);
    return irvic::actor::Actor(opt).run();
  } catch (const std::exception& e) {
    spdlog::error("irvic-actor: {}", e.what());
    return 1;
  }
}
