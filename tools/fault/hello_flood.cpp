// irvic-hello-flood URL [--sockets N] [--hellos M] [--interval-ms T] [--hold-s S] [--learner-pid P]:
// a hostile peer for robustness checks. Opens N sockets to a learner, sends M
// hellos on each (a new incarnation every time, T ms apart), never reads what
// comes back, holds the sockets S s, then closes them. With --learner-pid it
// prints the learner's resident memory before, at the flood's end, while
// held and after the close: what a flood makes the learner keep.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/net/sockets.h"
#include "common/wire/envelope.h"

using namespace irvic;

namespace {

// VmRSS of /proc/<pid>/status in MB, or -1 when the process is not there.
double resident_mb(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (f >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      f >> kb;
      return kb / 1024.0;
    }
  }
  return -1.0;
}

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"irvic-hello-flood: many sockets saying hello to a learner and never reading the answers"};
  std::string url;
  int sockets = 40, hellos = 70, interval_ms = 10, pid = 0;
  double hold_s = 15.0;
  app.add_option("url", url, "the learner's endpoint (its run dir's `endpoint` file)")->required();
  app.add_option("--sockets", sockets, "connections opened")->check(CLI::Range(1, 10000));
  app.add_option("--hellos", hellos, "hellos per socket, each with a new incarnation")->check(CLI::Range(1, 1000000));
  app.add_option("--interval-ms", interval_ms, "pause between rounds of one hello per socket")->check(CLI::Range(0, 60000));
  app.add_option("--hold-s", hold_s, "how long the sockets stay open after the last hello")->check(CLI::Range(0.0, 3600.0));
  app.add_option("--learner-pid", pid, "the learner process, to print its resident memory");
  CLI11_PARSE(app, argc, argv);

  auto report = [&](const char* when) {
    if (pid > 0) std::printf("%-28s learner RSS %.0f MB\n", when, resident_mb(pid));
    std::fflush(stdout);
  };
  try {
    report("before:");
    std::vector<std::unique_ptr<net::ControlClient>> clients;
    for (int i = 0; i < sockets; ++i) {
      clients.push_back(std::make_unique<net::ControlClient>());
      clients.back()->connect(url);
    }
    std::mt19937_64 rng(std::random_device{}());
    uint64_t sent = 0;
    for (int round = 0; round < hellos; ++round) {
      for (auto& c : clients) {
        proto::Envelope hello = wire::make_envelope("");
        hello.mutable_hello()->set_actor_incarnation(rng());
        hello.mutable_hello()->set_num_envs(64);
        hello.mutable_hello()->set_hostname("flood");
        sent += c->send(wire::encode_envelope(hello));
      }
      if (interval_ms > 0) sleep_s(interval_ms / 1000.0);
    }
    std::printf("sent %llu hellos on %d sockets\n", static_cast<unsigned long long>(sent), sockets);
    report("at the flood's end:");
    sleep_s(hold_s);
    report("held open:");
    clients.clear();
    sleep_s(5.0);
    report("5 s after closing:");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-hello-flood: %s\n", e.what());
    return 1;
  }
  return 0;
}
