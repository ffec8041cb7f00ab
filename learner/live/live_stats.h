#pragma once
// What the live view shows of a running learner: its counters, rates, queue,
// drops and actors (irvic-stats' reply, without protobuf) and its last
// metrics row. The learner builds one every half second and publishes it.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace irvic::proto {
class StatsReply;
}

namespace irvic::learner::live {

struct ActorThroughput {
  uint32_t actor_id = 0;
  std::string hostname;
  uint32_t pid = 0;
  uint32_t num_envs = 0;
  uint64_t env_steps = 0;
  double steps_per_s_10s = 0.0;
  double heartbeat_age_s = 0.0;
  uint64_t rollouts = 0;
};

struct LiveStats {
  std::string run_name;
  uint64_t version = 0;
  uint64_t updates = 0;
  uint64_t env_steps = 0;
  uint64_t total_env_steps = 0;
  double elapsed_s = 0.0;
  double steps_per_s_10s = 0.0;
  double steps_per_s_60s = 0.0;
  double updates_per_s_10s = 0.0;
  double policy_lag_min = 0.0, policy_lag_mean = 0.0, policy_lag_max = 0.0;
  uint32_t queue_rollouts = 0;
  uint32_t queue_envs = 0;
  uint32_t queue_capacity_envs = 0;
  std::map<std::string, uint64_t> dropped;   // by reason
  std::map<std::string, uint64_t> rejected;  // by reason
  double bytes_in_per_s = 0.0, bytes_out_per_s = 0.0;
  std::vector<ActorThroughput> actors;
  // The last metrics row (update and wait time, the method's scalars).
  std::vector<std::pair<std::string, double>> last_row;
};

LiveStats live_stats_from(const proto::StatsReply& reply);

}  // namespace irvic::learner::live
