#pragma once
// An actor's parameters: the version its policy samples with, the newest one
// the learner sent (loaded only when a rollout needs it: an actor without a
// credit skips the versions it would never sample with; with 8 actors, 6 of
// every 8 loads at lag 0), and the learner's shared-memory segment when it is
// on this host (closed for good after a failed read).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/methods/method.h"
#include "common/net/shared_parameters.h"
#include "irvic/wire.pb.h"

namespace irvic::actor {

class ParameterInbox {
 public:
  uint64_t loaded_version() const { return loaded_version_; }
  // The newest version this actor has, loaded or pending.
  uint64_t latest_version() const { return pending_ ? pending_->version() : loaded_version_; }
  // Keeps `p` (swapped out) when it is newer than latest_version().
  void offer(proto::Parameters& p);
  void clear_pending() { pending_.reset(); }
  // Into `policy`; false when a shared-memory version could not be read.
  // Throws when the learner's model is not the policy's.
  bool load(const proto::Parameters& p, methods::ActorPolicy& policy);
  // The pending version, if any, into `policy`; false (with the version in
  // *failed_version) when its shared-memory slot could not be read.
  bool load_pending(methods::ActorPolicy& policy, uint64_t* failed_version);

  // After a welcome: the segment it names, unless `allowed` is false or a
  // read failed before. Says which way parameters come in the log.
  void open_shared(const proto::Welcome& w, bool allowed, const std::string& tag);
  // After a failed read: parameters over the socket from now on.
  void stop_shared();
  // The open segment's token, for the heartbeat.
  std::optional<uint64_t> shared_token() const {
    return shared_ ? std::optional<uint64_t>(shared_->token()) : std::nullopt;
  }

 private:
  uint64_t loaded_version_ = 0;
  std::optional<proto::Parameters> pending_;
  std::unique_ptr<net::SharedParameterReader> shared_;
  bool shared_failed_ = false;
};

}  // namespace irvic::actor
