#include "learner/live/prometheus_text.h"

#include <cmath>
#include <sstream>

namespace irvic::learner::live {
namespace {

// The metrics row's scalars that /metrics exports as irvic_run_metric{name=...}:
// what a run's progress is judged by, whichever method has them.
constexpr const char* kHeadlineColumns[] = {
    "success_rate", "episode_return", "episode_length", "empowerment", "options_reached", "K",
    "beta",         "entropy",        "policy_loss",    "value_loss",  "inference_loss",  "option_restarts"};

class Exposition {
 public:
  explicit Exposition(const std::string& run) : run_label_("run=\"" + escape_label_value(run) + "\"") {}

  void family(const char* name, const char* type, const char* help) {
    out_ << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n';
    name_ = name;
  }
  // One sample of the current family; `labels` are more label pairs, already formatted.
  void sample(double value, const std::string& labels = "") {
    out_ << name_ << '{' << run_label_ << (labels.empty() ? "" : ",") << labels << "} " << number(value) << '\n';
  }
  std::string str() const { return out_.str(); }

 private:
  static std::string number(double v) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
  }
  std::ostringstream out_;
  std::string run_label_;
  std::string name_;
};

std::string label(const char* key, const std::string& value) {
  return std::string(key) + "=\"" + escape_label_value(value) + "\"";
}

double row_value(const LiveStats& s, const std::string& column) {
  for (const auto& [k, v] : s.last_row) {
    if (k == column) return v;
  }
  return NAN;
}

}  // namespace

std::string escape_label_value(const std::string& value) {
  std::string out;
  out.reserve(value.size());
  for (char ch : value) {
    if (ch == '\\') out += "\\\\";
    else if (ch == '"') out += "\\\"";
    else if (ch == '\n') out += "\\n";
    else out += ch;
  }
  return out;
}

std::string prometheus_text(const LiveStats& s) {
  Exposition e(s.run_name);
  e.family("irvic_env_steps_total", "counter", "Env steps in the rollouts trained on.");
  e.sample(static_cast<double>(s.env_steps));
  e.family("irvic_env_steps_budget", "gauge", "Env steps the run trains for (runtime.total_env_steps).");
  e.sample(static_cast<double>(s.total_env_steps));
  e.family("irvic_updates_total", "counter", "A2C updates applied.");
  e.sample(static_cast<double>(s.updates));
  e.family("irvic_parameter_version", "gauge", "The version of the parameters the actors sample with.");
  e.sample(static_cast<double>(s.version));
  e.family("irvic_elapsed_seconds", "gauge", "Training time of the run, earlier starts of its run dir included.");
  e.sample(s.elapsed_s);
  e.family("irvic_env_steps_per_second", "gauge", "Env steps trained on per second, over a window.");
  e.sample(s.steps_per_s_10s, label("window", "10s"));
  e.sample(s.steps_per_s_60s, label("window", "60s"));
  e.family("irvic_updates_per_second", "gauge", "Updates per second over the last 10 s.");
  e.sample(s.updates_per_s_10s);
  e.family("irvic_update_seconds", "gauge", "Time the last update took.");
  e.sample(row_value(s, "update_ms") / 1e3);
  e.family("irvic_wait_seconds", "gauge", "Time the learner waited for rollouts before the last update.");
  e.sample(row_value(s, "wait_ms") / 1e3);
  e.family("irvic_policy_lag", "gauge", "Versions between a rollout's parameters and its update, last 200 rollouts.");
  e.sample(s.policy_lag_min, label("stat", "min"));
  e.sample(s.policy_lag_mean, label("stat", "mean"));
  e.sample(s.policy_lag_max, label("stat", "max"));
  e.family("irvic_queue_rollouts", "gauge", "Rollouts waiting for an update.");
  e.sample(s.queue_rollouts);
  e.family("irvic_queue_envs", "gauge", "Envs in the rollouts waiting for an update.");
  e.sample(s.queue_envs);
  e.family("irvic_queue_capacity_envs", "gauge", "Envs the queue holds before it drops rollouts (queue_full).");
  e.sample(s.queue_capacity_envs);
  e.family("irvic_dropped_rollouts_total", "counter", "Rollouts dropped, by reason.");
  for (const auto& [reason, n] : s.dropped) e.sample(static_cast<double>(n), label("reason", reason));
  e.family("irvic_rejected_messages_total", "counter", "Messages or connections refused, by reason.");
  for (const auto& [reason, n] : s.rejected) e.sample(static_cast<double>(n), label("reason", reason));
  e.family("irvic_network_bytes_per_second", "gauge", "Bytes over the actors' sockets per second, last 10 s.");
  e.sample(s.bytes_in_per_s, label("direction", "in"));
  e.sample(s.bytes_out_per_s, label("direction", "out"));
  e.family("irvic_actors", "gauge", "Actors admitted.");
  e.sample(static_cast<double>(s.actors.size()));
  const auto actor_labels = [](const ActorThroughput& a) {
    return label("actor", std::to_string(a.actor_id)) + "," + label("host", a.hostname);
  };
  e.family("irvic_actor_env_steps_per_second", "gauge", "An actor's env steps per second, last 10 s.");
  for (const auto& a : s.actors) e.sample(a.steps_per_s_10s, actor_labels(a));
  e.family("irvic_actor_env_steps_total", "counter", "Env steps an actor delivered.");
  for (const auto& a : s.actors) e.sample(static_cast<double>(a.env_steps), actor_labels(a));
  e.family("irvic_actor_heartbeat_age_seconds", "gauge", "Time since an actor was last heard from.");
  for (const auto& a : s.actors) e.sample(a.heartbeat_age_s, actor_labels(a));
  e.family("irvic_run_metric", "gauge", "The method's scalars of the last update (metrics.jsonl's columns).");
  for (const char* column : kHeadlineColumns) {
    const double v = row_value(s, column);
    if (!std::isnan(v)) e.sample(v, label("name", column));
  }
  return e.str();
}

}  // namespace irvic::learner::live
