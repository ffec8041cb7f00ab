#include "learner/live/live_stats.h"

#include "irvic/wire.pb.h"

namespace irvic::learner::live {

LiveStats live_stats_from(const proto::StatsReply& r) {
  LiveStats s;
  s.run_name = r.run_name();
  s.version = r.version();
  s.updates = r.updates();
  s.env_steps = r.env_steps();
  s.total_env_steps = r.total_env_steps();
  s.elapsed_s = r.elapsed_s();
  s.steps_per_s_10s = r.steps_per_s_10s();
  s.steps_per_s_60s = r.steps_per_s_60s();
  s.updates_per_s_10s = r.updates_per_s_10s();
  s.policy_lag_min = r.policy_lag_min();
  s.policy_lag_mean = r.policy_lag_avg();
  s.policy_lag_max = r.policy_lag_max();
  s.queue_rollouts = r.queue_depth();
  s.queue_envs = r.queue_envs();
  s.queue_capacity_envs = r.queue_capacity_envs();
  for (const auto& c : r.dropped()) s.dropped[c.name()] = c.value();
  for (const auto& c : r.rejected()) s.rejected[c.name()] = c.value();
  s.bytes_in_per_s = r.bytes_in_per_s();
  s.bytes_out_per_s = r.bytes_out_per_s();
  for (const auto& a : r.actors()) {
    ActorThroughput t;
    t.actor_id = a.actor_id();
    t.hostname = a.hostname();
    t.pid = a.pid();
    t.num_envs = a.num_envs();
    t.env_steps = a.env_steps();
    t.steps_per_s_10s = a.steps_per_s_10s();
    t.heartbeat_age_s = a.heartbeat_age_s();
    t.rollouts = a.rollouts();
    s.actors.push_back(std::move(t));
  }
  return s;
}

}  // namespace irvic::learner::live
