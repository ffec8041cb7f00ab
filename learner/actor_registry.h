#pragma once
// The actors a learner knows: identity, incarnation, credits, liveness, rates.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "learner/rate_window.h"

namespace irvic::learner {

struct ActorRecord {
  int id = -1;
  uint64_t incarnation = 0;
  std::string peer;  // ZeroMQ routing id
  int num_envs = 0;
  std::string hostname;
  int64_t pid = 0;
  double joined_s = 0.0;
  double last_heard_s = 0.0;
  double welcomed_s = -1e300;  // when it was last sent a welcome
  // Welcomed and not heard from since (no heartbeat or rollout yet).
  bool pending() const { return last_heard_s <= welcomed_s; }
  uint32_t credits = 0;  // granted, rollout not yet received
  std::deque<double> credit_granted_s;  // when each of those credits was granted, oldest first
  double rollout_s = 0.0;  // running mean of grant-to-arrival time (0: no rollout yet)
  uint32_t reclaimed_unanswered = 0;  // reclaimed credits whose (late) rollout may still come
  uint64_t sent_version = 0;  // newest parameter version sent to it
  bool reads_shared_parameters = false;  // it opened this learner's shared-memory segment
  uint64_t env_steps = 0;  // in the rollouts the learner accepted from it
  uint64_t rollouts = 0;
  uint64_t next_sequence = 0;  // an actor numbers its rollouts 0, 1, ...: lower ones were seen
  RateWindow rate;
};

// A string a peer sent (its hostname), made safe for logs, stats and JSON:
// printable ASCII kept, every other byte written as \xNN, at most max_bytes
// of input read (then "..."). A peer cannot write fake log lines or break
// irvic-stats --json with bytes that are not UTF-8.
std::string printable_peer_string(const std::string& s, size_t max_bytes = 64);

class ActorRegistry {
 public:
  // Admits a hello. A known id with another incarnation is replaced (its
  // credits vanish with it); id < 0 gets the lowest free id. The hostname is
  // stored as printable_peer_string makes it.
  ActorRecord& admit(int requested_id, uint64_t incarnation, const std::string& peer, int num_envs,
                     const std::string& hostname, int64_t pid, double now_s, bool* replaced);
  ActorRecord* by_peer(const std::string& peer);
  ActorRecord* find(int id);
  // Grants rollout credits round-robin over the actors with room (fewer than
  // per_actor outstanding, owing no rollout of a reclaimed credit) until
  // queued_envs plus the envs of all outstanding credits reach target_envs.
  // Returns the actors granted one, in grant order (one entry per credit).
  std::vector<ActorRecord*> grant_credits(int queued_envs, int target_envs, uint32_t per_actor, double now_s);
  // Credits, in the order the actor answers them (one rollout per credit).
  void granted(ActorRecord& a, double now_s);
  void answered(ActorRecord& a, double now_s);
  // Liveness: takes back credits held past their deadline, 10x the actor's
  // own grant-to-arrival time (at least min_deadline_s; first_deadline_s
  // before its first rollout), so that one stuck or hostile actor cannot hold
  // the run. Returns (actor id, seconds held) per reclaimed credit.
  std::vector<std::pair<int, double>> reclaim_overdue(double now_s, double min_deadline_s, double first_deadline_s);
  // Removes actors silent for more than timeout_s; returns their ids.
  std::vector<int> expire(double now_s, double timeout_s);
  void remove(int id);

  std::map<int, ActorRecord>& all() { return actors_; }
  const std::map<int, ActorRecord>& all() const { return actors_; }
  size_t size() const { return actors_.size(); }
  size_t pending() const;

 private:
  std::map<int, ActorRecord> actors_;
  int next_credit_actor_ = 0;  // where the round-robin goes on
};

}  // namespace irvic::learner
