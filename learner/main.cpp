// irvic-learner --config FILE --run-dir DIR [--set field=value]...
//   [--embedded-actors N]: the learner, optionally with N actors as threads of
//   this process (use an inproc:// learner_url for the embedded default).
//   [--curve-key FILE --curve-allow PATH]: only actors whose CURVE public key
//   is on the allow list may connect (multi-host; keys from irvic-keygen).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include "common/models/threads.h"
#include "common/system/allocator.h"

#include <atomic>
#include <csignal>
#include <filesystem>
#include <thread>

#include "actor/actor.h"
#include "common/config/run_config.h"
#include "learner/learner.h"
#include "learner/run_paths.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irvic learner: A2C updates, parameter broadcast, checkpoints, metrics"};
  std::string config_path, run_dir;
  std::vector<std::string> overrides;
  int embedded_actors = 0;
  bool quiet = false;
  std::string curve_key, curve_allow;
  app.add_option("--config", config_path, "run config (protobuf text format); default: <run-dir>/config.pbtxt");
  app.add_option("--run-dir", run_dir, "run directory: config, logs, metrics, checkpoints")->required();
  app.add_option("--set", overrides, "override a config field, e.g. --set a2c.lr=1e-3 (repeatable)");
  app.add_option("--embedded-actors", embedded_actors, "run N actors as threads of this process")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet", quiet, "no live progress line");
  app.add_option("--curve-key", curve_key, "this learner's CURVE key pair (a .key file from irvic-keygen)");
  app.add_option("--curve-allow", curve_allow, "the actors' CURVE public keys: a .pub file or a folder of them");
  CLI11_PARSE(app, argc, argv);

  irvic::system::keep_freed_memory_mapped();
  irvic::models::use_single_thread();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    if (config_path.empty()) {
      config_path = irvic::learner::RunPaths(run_dir).config();
      if (!std::filesystem::exists(config_path)) {
        throw irvic::config::ConfigError("no --config given and " + config_path + " does not exist");
      }
    }
    auto config = irvic::config::load_run_config(config_path);
    irvic::config::apply_overrides(config, overrides);
    irvic::config::validate(config);

    irvic::learner::LearnerOptions opt;
    opt.config = config;
    opt.run_dir = run_dir;
    opt.stop = &g_stop;
    opt.progress = !quiet;
    if (curve_key.empty() != curve_allow.empty()) {
      throw std::invalid_argument("--curve-key and --curve-allow go together (CURVE without an allow list lets "
                                  "anyone with the learner's public key in)");
    }
    if (!curve_key.empty()) opt.curve = irvic::net::ServerCurve{irvic::net::load_curve_key_pair(curve_key), curve_allow};
    irvic::learner::Learner learner(opt);
    const std::string endpoint = learner.start();

    std::atomic<bool> actors_stop{false};
    std::vector<std::thread> actors;
    // However the learner ends (a lost data-parallel peer throws), the
    // embedded actors stop and are joined before the process exits.
    struct JoinActors {
      std::atomic<bool>& stop;
      std::vector<std::thread>& threads;
      ~JoinActors() {
        stop = true;
        for (auto& t : threads) t.join();
      }
    } join_actors{actors_stop, actors};
    for (int i = 0; i < embedded_actors; ++i) {
      actors.emplace_back([&, i] {
        irvic::actor::ActorOptions a;
        a.learner_url = endpoint;
        a.actor_id = i;
        a.stop = &actors_stop;
        // The learner's own key is always allowed: embedded actors use it.
        if (opt.curve) a.curve = irvic::net::ClientCurve{opt.curve->key, opt.curve->key.public_key};
        try {
          irvic::actor::Actor(a).run();
        } catch (const std::exception& e) {
          spdlog::error("embedded actor {}: {}", i, e.what());
        }
      });
    }
    return learner.run();
  } catch (const std::exception& e) {
    spdlog::error("irvic-learner: {}", e.what());
    return 1;
  }
}
