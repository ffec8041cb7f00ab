#include "learner/training_progress.h"

#include <cmath>
#include <cstdio>

#include "common/system/clock.h"

namespace irvic::learner {

std::string human_count(double v) {
  char buf[32];
  if (v >= 1e6) {
    std::snprintf(buf, sizeof(buf), "%.2fM", v / 1e6);
  } else if (v >= 1e3) {
    std::snprintf(buf, sizeof(buf), "%.1fk", v / 1e3);
  } else {
    std::snprintf(buf, sizeof(buf), "%.0f", v);
  }
  return buf;
}

std::string human_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = static_cast<long>(s);
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

void TrainingProgress::start_clock(double now_s) {
  started_s_ = now_s;
  step_rate_.sample(now_s, counters.env_steps);
  update_rate_.sample(now_s, counters.updates);
}

double TrainingProgress::elapsed_s() const {
  return counters.elapsed_before_s + (system::monotonic_s() - started_s_);
}

void TrainingProgress::count_update(uint64_t envs, int rollout_steps) {
  ++counters.version;
  ++counters.updates;
  counters.env_steps += envs * static_cast<uint64_t>(rollout_steps);
}

void TrainingProgress::sample_rates(double now_s) {
  step_rate_.sample(now_s, counters.env_steps);
  update_rate_.sample(now_s, counters.updates);
}

double TrainingProgress::headline_value() const {
  if (headline_metric_ == "success_rate") return episodes_.success_rate();
  for (const auto& [k, v] : method_metrics_) {
    if (k == headline_metric_) return v;
  }
  return NAN;
}

void TrainingProgress::fill_stats(const std::string& run_name, uint64_t total_env_steps,
                                  proto::StatsReply* s) const {
  s->set_run_name(run_name);
  s->set_version(counters.version);
  s->set_updates(counters.updates);
  s->set_env_steps(counters.env_steps);
  s->set_total_env_steps(total_env_steps);
  s->set_elapsed_s(elapsed_s());
  s->set_steps_per_s_10s(step_rate_.rate(10));
  s->set_steps_per_s_60s(step_rate_.rate(60));
  s->set_updates_per_s_10s(update_rate_.rate(10));
  if (!lags_.empty()) {
    s->set_policy_lag_min(static_cast<double>(lags_.min()));
    s->set_policy_lag_max(static_cast<double>(lags_.max()));
    s->set_policy_lag_avg(lags_.mean());
  }
  for (const auto& [lag, n] : lags_.histogram()) {
    auto* c = s->add_lag_histogram();
    c->set_name(std::to_string(lag));
    c->set_value(n);
  }
  s->set_method_metric_name(headline_metric_);
  s->set_method_metric(headline_value());
}

std::string TrainingProgress::progress_line(const std::string& run_name, uint64_t total_env_steps,
                                            size_t actors) const {
  const double rate = step_rate_.rate(10);
  const double total = static_cast<double>(total_env_steps);
  const double remaining = total - static_cast<double>(counters.env_steps);
  char line[512];
  std::snprintf(line, sizeof(line),
                "[%s] v%llu | %s/%s steps (%.1f%%) | %s steps/s | %.1f upd/s | lag %.2f | %s %.3f | return %.3f | "
                "%zu actors | ETA %s",
                run_name.c_str(), static_cast<unsigned long long>(counters.version),
                human_count(static_cast<double>(counters.env_steps)).c_str(), human_count(total).c_str(),
                100.0 * static_cast<double>(counters.env_steps) / total, human_count(rate).c_str(),
                update_rate_.rate(10), lags_.mean(), headline_metric_.c_str(), headline_value(),
                episodes_.mean_return(), actors, human_duration(rate > 0 ? remaining / rate : NAN).c_str());
  return line;
}

}  // namespace irvic::learner
