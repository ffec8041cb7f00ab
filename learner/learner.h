#pragma once
// The learner: binds its endpoint, admits actors, grants rollout credits,
// applies A2C updates with the method's objective, sends every new parameter
// version to the actors that sample with it, writes metrics and checkpoints,
// and resumes from the latest checkpoint of its run dir.
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "common/net/curve_keys.h"
#include "irvic/config.pb.h"

namespace irvic::learner {

struct LearnerOptions {
  proto::RunConfig config;
  std::string run_dir;
  const std::atomic<bool>* stop = nullptr;  // set by signal handlers
  bool progress = true;                      // print the live progress line
  // Only CURVE clients with a key on the allow list may connect (tcp://, ipc://).
  std::optional<net::ServerCurve> curve;
};

class Learner {
 public:
  explicit Learner(LearnerOptions options);
  ~Learner();
  // Binds the endpoint (so embedded actors can connect) and resumes; returns
  // the endpoint actually bound.
  std::string start();
  // Runs until the step budget is reached or `stop` is set. Returns 0.
  int run();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace irvic::learner
