#pragma once
// The learners of a data-parallel run over LibTorch's c10d Gloo process
// group: rank 0 serves the rendezvous (a c10d TCPStore) at the store
// address, every rank registers there, then Gloo connects each pair of ranks
// directly. This header keeps torch and Gloo out of its includers.
#include <memory>
#include <string>

#include "common/methods/learner_group.h"

namespace irvic::learner {

struct GlooGroupOptions {
  int rank = 0;
  int world_size = 1;
  std::string store_host = "127.0.0.1";
  int store_port = 29500;
  // The address this rank's Gloo connections bind, reachable by the others.
  std::string interface_address = "127.0.0.1";
  // For the rendezvous and for every collective.
  double timeout_s = 600;
};

class GlooGroup final : public methods::LearnerGroup {
 public:
  // Blocks until every rank has joined. Throws methods::LearnerGroupError
  // saying which rendezvous failed and what to check, as does every
  // collective that fails.
  explicit GlooGroup(const GlooGroupOptions& options);
  ~GlooGroup() override;
  int rank() const override { return options_.rank; }
  int world_size() const override { return options_.world_size; }
  void sum(float* values, int64_t n) override;
  void sum(double* values, int64_t n) override;
  void broadcast(std::string& bytes, int root) override;
  // Wall time spent in collectives so far: the transfers, and the waits for
  // slower ranks.
  double collective_s() const;

 private:
  struct Impl;
  GlooGroupOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace irvic::learner
