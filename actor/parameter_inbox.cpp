#include "actor/parameter_inbox.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "common/wire/parameters_codec.h"

namespace irvic::actor {

void ParameterInbox::offer(proto::Parameters& p) {
  if (p.version() <= latest_version()) return;
  if (!pending_) pending_.emplace();
  pending_->Swap(&p);
}

bool ParameterInbox::load(const proto::Parameters& p, methods::ActorPolicy& policy) {
  const wire::DecodedParameters d = wire::decode_parameters(p);
  if (d.signature != policy.model_signature()) {
    throw std::runtime_error("the learner's model (" + d.signature.substr(0, 60) +
                             "...) does not match this actor's; are both built from the same source?");
  }
  methods::ParameterView view;
  view.version = d.version;
  for (const auto& s : d.state) view.state.push_back({s.name, s.shape, std::vector<float>(s.data, s.data + s.size)});
  if (!d.in_shared_memory) {
    view.flat = d.flat.data;
    view.size = d.flat.numel();
    policy.set_parameters(view);
    loaded_version_ = d.version;
    return true;
  }
  if (!shared_) return false;
  // Loaded straight from the segment; the sequence lock then says whether
  // the learner rewrote the slot meanwhile (then the welcome reloads).
  const auto read = shared_->begin_read(d.version);
  if (!read) return false;
  view.flat = read->values;
  view.size = static_cast<int64_t>(shared_->floats());
  wire::require_finite({view.flat, {view.size}}, "parameters");
  policy.set_parameters(view);
  if (!shared_->end_read(*read)) return false;
  loaded_version_ = d.version;
  return true;
}

bool ParameterInbox::load_pending(methods::ActorPolicy& policy, uint64_t* failed_version) {
  if (!pending_) return true;
  const proto::Parameters p = std::move(*pending_);
  pending_.reset();
  if (load(p, policy)) return true;
  *failed_version = p.version();
  return false;
}

void ParameterInbox::open_shared(const proto::Welcome& w, bool allowed, const std::string& tag) {
  shared_.reset();
  if (!allowed || shared_failed_ || !w.has_shared_parameters()) return;
  const auto& sp = w.shared_parameters();
  std::string why;
  shared_ = net::SharedParameterReader::open(sp.name(), sp.token(), sp.floats(), &why);
  if (shared_) {
    spdlog::info("{}: parameters from the learner's shared memory {}", tag, sp.name());
  } else {
    spdlog::info("{}: parameters over the socket: {}", tag, why);
  }
}

void ParameterInbox::stop_shared() {
  shared_.reset();
  shared_failed_ = true;
}

}  // namespace irvic::actor
