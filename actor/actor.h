#pragma once
// An actor: M envs in a VectorEnv, batched inference with the parameters
// its credits ask for, rollouts streamed to the learner as the credits allow.
// Joins with a hello, survives learner restarts (re-hellos), exits when told.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "common/net/curve_keys.h"

namespace irvic::actor {

struct ActorOptions {
  std::string learner_url;
  int actor_id = -1;          // -1: the learner assigns one
  int num_envs = 0;           // 0: the run config's runtime.envs_per_actor
  std::string run_id;         // join only this run ("" = whichever answers)
  const std::atomic<bool>* stop = nullptr;  // set to leave at once (signals, embedded mode)
  // Give up when no learner answers for this long (0 = keep trying).
  double give_up_after_s = 0.0;
  // For a CURVE learner (tcp://, ipc://): this actor's key pair and the learner's public key.
  std::optional<net::ClientCurve> curve;
  // Read parameters from the learner's shared memory when it is on this host.
  bool shared_memory = true;
};

// The exit status of an actor that the run cannot use as configured (the
// learner refused it for good, or its rollouts exceed the message limit):
// starting it again would fail the same way, so launchers do not.
inline constexpr int kExitRefused = 3;

class Actor {
 public:
  explicit Actor(ActorOptions options);
  ~Actor();
  // 0 when the learner said shut down or `stop` was set; kExitRefused when
  // the run cannot use this actor; 1 on another fatal error (no learner within
  // give_up_after_s, a failed handshake).
  int run();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace irvic::actor
