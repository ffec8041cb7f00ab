#include "learner/data_parallel/gloo_group.h"

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#include <torch/torch.h>

#include <chrono>
#include <stdexcept>
#include <vector>

namespace irvic::learner {
namespace {

std::string what_of(const std::exception& e) {
  if (const auto* c10 = dynamic_cast<const c10::Error*>(&e)) return c10->what_without_backtrace();
  return e.what();
}

}  // namespace

struct GlooGroup::Impl {
  c10::intrusive_ptr<c10d::TCPStore> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
  double collective_s = 0;
  std::chrono::steady_clock::time_point started;  // of the collective in flight

  // Waits for one collective; a peer that died or stalled past the timeout
  // ends the run with the cause.
  void wait(const c10::intrusive_ptr<c10d::Work>& work, const char* what, const GlooGroupOptions& o) {
    try {
      work->wait();
      collective_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    } catch (const std::exception& e) {
      throw methods::LearnerGroupError("data-parallel learner " + std::to_string(o.rank) + " of " +
                               std::to_string(o.world_size) + ": " + what + " failed (" + what_of(e) +
                               "): another learner died or stalled for more than runtime.data_parallel.timeout_s; "
                               "the run stops, and restarting every rank resumes it from rank 0's newest checkpoint");
    }
  }

  void allreduce(at::Tensor t, const GlooGroupOptions& o) {
    started = std::chrono::steady_clock::now();
    std::vector<at::Tensor> tensors{std::move(t)};
    wait(group->allreduce(tensors), "a sum across the learners", o);
  }

  void broadcast(at::Tensor t, int root, const GlooGroupOptions& o) {
    started = std::chrono::steady_clock::now();
    std::vector<at::Tensor> tensors{std::move(t)};
    c10d::BroadcastOptions bo;
    bo.rootRank = root;
    wait(group->broadcast(tensors, bo), "a broadcast from one learner", o);
  }
};

GlooGroup::GlooGroup(const GlooGroupOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(options.timeout_s * 1e3));
  const std::string where = options.store_host + ":" + std::to_string(options.store_port);
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(options.store_port);
    so.isServer = options.rank == 0;
    so.numWorkers = static_cast<size_t>(options.world_size);
    so.timeout = timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(options.store_host, so);
    auto go = c10d::ProcessGroupGloo::Options::create(timeout);
    go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname(options.interface_address));
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, options.rank, options.world_size, go);
  } catch (const std::exception& e) {
    throw methods::LearnerGroupError("data-parallel learner " + std::to_string(options.rank) + " of " +
                             std::to_string(options.world_size) + ": the rendezvous at " + where + " failed (" +
                             what_of(e) + "); start all " + std::to_string(options.world_size) +
                             " learners within runtime.data_parallel.timeout_s with the same store_address and "
                             "world_size, rank 0 where that address points, and an interface_address the others "
                             "reach");
  }
}

GlooGroup::~GlooGroup() = default;

double GlooGroup::collective_s() const { return impl_->collective_s; }

void GlooGroup::sum(float* values, int64_t n) {
  if (n > 0) impl_->allreduce(torch::from_blob(values, {n}, torch::kFloat32), options_);
}

void GlooGroup::sum(double* values, int64_t n) {
  if (n > 0) impl_->allreduce(torch::from_blob(values, {n}, torch::kFloat64), options_);
}

void GlooGroup::broadcast(std::string& bytes, int root) {
  int64_t size = static_cast<int64_t>(bytes.size());
  impl_->broadcast(torch::from_blob(&size, {1}, torch::kInt64), root, options_);
  bytes.resize(static_cast<size_t>(size));
  if (size > 0) impl_->broadcast(torch::from_blob(bytes.data(), {size}, torch::kUInt8), root, options_);
}

}  // namespace irvic::learner
