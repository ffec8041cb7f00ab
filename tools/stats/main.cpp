// irvic-stats URL [--json] [--once] [--curve-key FILE --learner-key FILE]: a live table of a learner's throughput:
// total and per-actor env steps/s (10 s and 60 s windows), updates/s, policy
// lag, queue depth, dropped and rejected messages by reason, bytes/s, and the
// heartbeat age of every actor.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/net/sockets.h"
#include "common/wire/envelope.h"

using namespace irvic;

namespace {

std::string human(double v) {
  char buf[32];
  if (!std::isfinite(v)) return "-";
  if (std::fabs(v) >= 1e6) {
    std::snprintf(buf, sizeof(buf), "%.2fM", v / 1e6);
  } else if (std::fabs(v) >= 1e3) {
    std::snprintf(buf, sizeof(buf), "%.1fk", v / 1e3);
  } else {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  }
  return buf;
}

std::string counters(const google::protobuf::RepeatedPtrField<proto::CounterValue>& cs) {
  std::string out;
  for (const auto& c : cs) out += (out.empty() ? "" : ", ") + c.name() + " " + std::to_string(c.value());
  return out.empty() ? "none" : out;
}

nlohmann::json to_json(const proto::StatsReply& s) {
  nlohmann::json j;
  j["run"] = s.run_name();
  j["version"] = s.version();
  j["env_steps"] = s.env_steps();
  j["total_env_steps"] = s.total_env_steps();
  j["elapsed_s"] = s.elapsed_s();
  j["steps_per_s_10s"] = s.steps_per_s_10s();
  j["steps_per_s_60s"] = s.steps_per_s_60s();
  j["updates_per_s_10s"] = s.updates_per_s_10s();
  j["policy_lag"] = {{"min", s.policy_lag_min()}, {"avg", s.policy_lag_avg()}, {"max", s.policy_lag_max()}};
  j["queue_depth"] = s.queue_depth();
  j["queue_envs"] = s.queue_envs();
  j["queue_capacity_envs"] = s.queue_capacity_envs();
  j["bytes_in_per_s"] = s.bytes_in_per_s();
  j["bytes_out_per_s"] = s.bytes_out_per_s();
  for (const auto& c : s.dropped()) j["dropped"][c.name()] = c.value();
  for (const auto& c : s.rejected()) j["rejected"][c.name()] = c.value();
  for (const auto& c : s.lag_histogram()) j["policy_lag_histogram"][c.name()] = c.value();
  if (!j.contains("dropped")) j["dropped"] = nlohmann::json::object();
  if (!j.contains("rejected")) j["rejected"] = nlohmann::json::object();
  j[s.method_metric_name()] = std::isfinite(s.method_metric()) ? nlohmann::json(s.method_metric()) : nlohmann::json();
  j["actors"] = nlohmann::json::array();
  for (const auto& a : s.actors()) {
    j["actors"].push_back({{"id", a.actor_id()},
                           {"hostname", a.hostname()},
                           {"pid", a.pid()},
                           {"envs", a.num_envs()},
                           {"env_steps", a.env_steps()},
                           {"steps_per_s_10s", a.steps_per_s_10s()},
                           {"steps_per_s_60s", a.steps_per_s_60s()},
                           {"heartbeat_age_s", a.heartbeat_age_s()},
                           {"rollouts", a.rollouts()},
                           {"credits", a.credits_outstanding()},
                           {"parameters_via", a.shared_memory_parameters() ? "shared_memory" : "socket"}});
  }
  return j;
}

void print_table(const proto::StatsReply& s) {
  std::printf("run %s | version %llu | %s / %s env steps | %.0f s\n", s.run_name().c_str(),
              static_cast<unsigned long long>(s.version()), human(s.env_steps()).c_str(),
              human(s.total_env_steps()).c_str(), s.elapsed_s());
  std::printf("env steps/s %s (10 s), %s (60 s) | updates/s %.1f | policy lag min %.0f avg %.2f max %.0f | queue %u rollouts, %u / %u envs\n",
              human(s.steps_per_s_10s()).c_str(), human(s.steps_per_s_60s()).c_str(), s.updates_per_s_10s(),
              s.policy_lag_min(), s.policy_lag_avg(), s.policy_lag_max(), s.queue_depth(), s.queue_envs(),
              s.queue_capacity_envs());
  std::printf("bytes/s in %s, out %s | %s %.3f\n", human(s.bytes_in_per_s()).c_str(),
              human(s.bytes_out_per_s()).c_str(), s.method_metric_name().c_str(), s.method_metric());
  std::printf("dropped: %s | rejected: %s\n", counters(s.dropped()).c_str(), counters(s.rejected()).c_str());
  std::printf("%5s %-16s %8s %5s %10s %12s %12s %10s %9s %7s %7s\n", "actor", "host", "pid", "envs", "env steps",
              "steps/s 10s", "steps/s 60s", "heartbeat", "rollouts", "credits", "params");
  for (const auto& a : s.actors()) {
    std::printf("%5d %-16s %8lld %5d %10s %12s %12s %9.1fs %9llu %7u %7s\n", a.actor_id(), a.hostname().c_str(),
                static_cast<long long>(a.pid()), a.num_envs(), human(a.env_steps()).c_str(),
                human(a.steps_per_s_10s()).c_str(), human(a.steps_per_s_60s()).c_str(), a.heartbeat_age_s(),
                static_cast<unsigned long long>(a.rollouts()), a.credits_outstanding(),
                a.shared_memory_parameters() ? "shm" : "socket");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Live throughput table of an irvic learner"};
  std::string url;
  bool json = false, once = false;
  double interval_s = 2.0, timeout_s = 5.0;
  app.add_option("url", url, "the learner's URL (its run dir's `endpoint` file holds it)")->required();
  app.add_flag("--json", json, "one JSON object per line instead of a table");
  app.add_flag("--once", once, "print once and exit");
  app.add_option("--interval", interval_s, "seconds between refreshes")->check(CLI::PositiveNumber);
  app.add_option("--timeout", timeout_s, "give up when the learner does not answer for this long")
      ->check(CLI::PositiveNumber);
  std::string curve_key, learner_key;
  app.add_option("--curve-key", curve_key, "a CURVE key pair on the learner's allow list (a .key file)");
  app.add_option("--learner-key", learner_key, "the learner's CURVE public key (its .pub file)");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto curve = net::client_curve_from_files(curve_key, learner_key);
    net::ControlClient client;
    client.connect(url, curve ? &*curve : nullptr);
    proto::Envelope request = wire::make_envelope("");
    request.mutable_stats_request();
    const std::string bytes = wire::encode_envelope(request);
    proto::Envelope reply;
    for (;;) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
      bool answered = false;
      while (!answered && std::chrono::steady_clock::now() < deadline) {
        client.send(bytes);
        net::Received msg;
        if (!client.receive(500, msg)) {
          if (!client.handshake_failure().empty()) break;  // refused: retrying cannot help
          continue;
        }
        if (wire::decode_envelope(msg.data, msg.size, "", &reply) == wire::DecodeStatus::Ok && reply.has_stats_reply()) {
          answered = true;
        }
      }
      if (!answered) {
        const std::string why = client.handshake_failure();
        if (!why.empty()) {
          std::fprintf(stderr, "irvic-stats: cannot reach %s: %s\n", url.c_str(), why.c_str());
        } else {
          std::fprintf(stderr, "irvic-stats: no answer from %s within %.0f s\n", url.c_str(), timeout_s);
        }
        return 1;
      }
      if (json) {
        std::printf("%s\n", to_json(reply.stats_reply()).dump().c_str());
        std::fflush(stdout);
      } else {
        if (!once) std::printf("\033[2J\033[H");
        print_table(reply.stats_reply());
      }
      if (once) return 0;
      std::this_thread::sleep_for(std::chrono::duration<double>(interval_s));
      // Drop answers to retried requests.
      net::Received stale;
      while (client.receive(0, stale)) {
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-stats: %s\n", e.what());
    return 1;
  }
}
