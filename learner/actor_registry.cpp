#include "learner/actor_registry.h"

#include <algorithm>

namespace irvic::learner {

std::string printable_peer_string(const std::string& s, size_t max_bytes) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  const size_t n = std::min(s.size(), max_bytes);
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (s.size() > max_bytes) out += "...";
  return out;
}

ActorRecord& ActorRegistry::admit(int requested_id, uint64_t incarnation, const std::string& peer, int num_envs,
                                  const std::string& hostname, int64_t pid, double now_s, bool* replaced) {
  *replaced = false;
  // The same socket saying hello again keeps its id.
  if (requested_id < 0) {
    if (ActorRecord* same = by_peer(peer)) requested_id = same->id;
  }
  int id = requested_id;
  if (id < 0) {
    id = 0;
    while (actors_.count(id)) ++id;
  }
  // A peer that held another id before is gone from there.
  for (auto it = actors_.begin(); it != actors_.end(); ++it) {
    if (it->second.peer == peer && it->first != id) {
      actors_.erase(it);
      break;
    }
  }
  auto it = actors_.find(id);
  if (it != actors_.end()) *replaced = it->second.incarnation != incarnation || it->second.peer != peer;
  ActorRecord r;
  if (it != actors_.end() && !*replaced) r = it->second;
  r.id = id;
  r.incarnation = incarnation;
  r.peer = peer;
  r.num_envs = num_envs;
  r.hostname = printable_peer_string(hostname);
  r.pid = pid;
  if (r.joined_s == 0.0) r.joined_s = now_s;
  r.last_heard_s = now_s;
  r.credits = 0;
  r.credit_granted_s.clear();
  r.reclaimed_unanswered = 0;
  actors_[id] = std::move(r);
  return actors_[id];
}

size_t ActorRegistry::pending() const {
  size_t n = 0;
  for (const auto& [id, a] : actors_) n += a.pending();
  return n;
}

std::vector<ActorRecord*> ActorRegistry::grant_credits(int queued_envs, int target_envs, uint32_t per_actor,
                                                       double now_s) {
  std::vector<ActorRecord*> grants;
  int pipeline = queued_envs;
  for (const auto& [id, a] : actors_) pipeline += static_cast<int>(a.credits) * a.num_envs;
  while (pipeline < target_envs && !actors_.empty()) {
    ActorRecord* pick = nullptr;
    auto it = actors_.lower_bound(next_credit_actor_);
    for (size_t n = 0; n < actors_.size(); ++n, ++it) {
      if (it == actors_.end()) it = actors_.begin();
      if (it->second.credits < per_actor && it->second.reclaimed_unanswered == 0) {
        pick = &it->second;
        break;
      }
    }
    if (!pick) break;
    granted(*pick, now_s);
    next_credit_actor_ = pick->id + 1;
    pipeline += pick->num_envs;
    grants.push_back(pick);
  }
  return grants;
}

void ActorRegistry::granted(ActorRecord& a, double now_s) {
  ++a.credits;
  a.credit_granted_s.push_back(now_s);
}

void ActorRegistry::answered(ActorRecord& a, double now_s) {
  // The oldest outstanding credit is the one answered; a reclaimed one was older.
  if (a.reclaimed_unanswered > 0) {
    --a.reclaimed_unanswered;
    return;
  }
  if (a.credits == 0) return;
  --a.credits;
  const double took_s = now_s - a.credit_granted_s.front();
  a.credit_granted_s.pop_front();
  a.rollout_s = a.rollout_s == 0.0 ? took_s : 0.8 * a.rollout_s + 0.2 * took_s;
}

std::vector<std::pair<int, double>> ActorRegistry::reclaim_overdue(double now_s, double min_deadline_s,
                                                                   double first_deadline_s) {
  std::vector<std::pair<int, double>> reclaimed;
  for (auto& [id, a] : actors_) {
    const double deadline_s = a.rollout_s > 0.0 ? std::max(min_deadline_s, 10.0 * a.rollout_s) : first_deadline_s;
    while (!a.credit_granted_s.empty() && now_s - a.credit_granted_s.front() > deadline_s) {
      reclaimed.emplace_back(id, now_s - a.credit_granted_s.front());
      a.credit_granted_s.pop_front();
      --a.credits;
      ++a.reclaimed_unanswered;
    }
  }
  return reclaimed;
}

ActorRecord* ActorRegistry::by_peer(const std::string& peer) {
  for (auto& [id, r] : actors_) {
    if (r.peer == peer) return &r;
  }
  return nullptr;
}

ActorRecord* ActorRegistry::find(int id) {
  auto it = actors_.find(id);
  return it == actors_.end() ? nullptr : &it->second;
}

std::vector<int> ActorRegistry::expire(double now_s, double timeout_s) {
  std::vector<int> gone;
  for (auto it = actors_.begin(); it != actors_.end();) {
    if (now_s - it->second.last_heard_s > timeout_s) {
      gone.push_back(it->first);
      it = actors_.erase(it);
    } else {
      ++it;
    }
  }
  return gone;
}

void ActorRegistry::remove(int id) { actors_.erase(id); }

}  // namespace irvic::learner
