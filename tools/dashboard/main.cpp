// irvic-dashboard DIR... [--address A] [--port P]: the learning curves of
// every run directory under the folders named, finished or live, side by
// side on one page (the live view's, learner/live/), like tensorboard
// --logdir. Reads run directories only; new runs appear as they start.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "learner/live/live_server.h"
#include "learner/live/run_catalog.h"

using namespace irvic::learner::live;

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Serves the learning curves of the run directories under DIR... on one page"};
  std::vector<std::string> roots;
  LiveServerOptions options;
  app.add_option("dirs", roots, "Folders holding run directories (searched 6 levels deep)")->required()->check(CLI::ExistingDirectory);
  app.add_option("--address", options.address, "Address to listen on (loopback: reach it through an ssh tunnel)")
      ->capture_default_str();
  app.add_option("--port", options.port, "Port (0: any free one)")->capture_default_str()->check(CLI::Range(0, 65535));
  CLI11_PARSE(app, argc, argv);
  try {
    auto catalog = RunCatalog::of_folders(roots);
    LiveServer server(options, *catalog);
    const std::string url = server.start();
    std::string folders;
    for (const auto& r : roots) folders += (folders.empty() ? "" : ", ") + r;
    std::printf("irvic-dashboard: %zu runs under %s at %s (Ctrl-C stops)\n", catalog->size(), folders.c_str(),
                url.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    server.stop();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
