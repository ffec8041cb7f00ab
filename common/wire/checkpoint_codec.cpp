#include "common/wire/checkpoint_codec.h"

#include "common/wire/tensor_codec.h"
#include "irvic/checkpoint.pb.h"

namespace irvic::wire {

std::string encode_checkpoint(const CheckpointData& d) {
  proto::Checkpoint c;
  c.set_run_id(d.run_id);
  c.set_version(d.version);
  c.set_env_steps(d.env_steps);
  c.set_updates(d.updates);
  c.set_episodes(d.episodes);
  c.set_dropped_rollouts(d.dropped_rollouts);
  c.set_elapsed_s(d.elapsed_s);
  c.set_model_signature(d.model_signature);
  encode_tensor(c.mutable_parameters(), {static_cast<int64_t>(d.parameters.size())}, d.parameters.data());
  for (const auto& a : d.method_state) {
    auto* nt = c.add_method_state();
    nt->set_name(a.name);
    encode_tensor(nt->mutable_tensor(), a.shape, a.values.data());
  }
  c.set_config_text(d.config_text);
  for (uint64_t w : d.rng_state) c.add_rng_state(w);
  std::string out;
  c.SerializeToString(&out);
  return out;
}

CheckpointData decode_checkpoint(const std::string& bytes) {
  proto::Checkpoint c;
  if (!c.ParseFromString(bytes)) throw WireError("undecodable", "not a checkpoint (cannot parse)");
  if (!c.has_parameters() || !c.has_version() || c.rng_state_size() != 4) {
    throw WireError("incomplete", "checkpoint is missing fields");
  }
  CheckpointData d;
  d.run_id = c.run_id();
  d.version = c.version();
  d.env_steps = c.env_steps();
  d.updates = c.updates();
  d.episodes = c.episodes();
  d.dropped_rollouts = c.dropped_rollouts();
  d.elapsed_s = c.elapsed_s();
  d.model_signature = c.model_signature();
  const auto p = decode_tensor<float>(c.parameters(), "parameters", {-1});
  d.parameters.assign(p.data, p.data + p.numel());
  for (const auto& nt : c.method_state()) {
    const auto v = decode_tensor<float>(nt.tensor(), nt.name());
    d.method_state.push_back({nt.name(), v.shape, std::vector<float>(v.data, v.data + v.numel())});
  }
  d.config_text = c.config_text();
  for (int i = 0; i < 4; ++i) d.rng_state[i] = c.rng_state(i);
  return d;
}

}  // namespace irvic::wire
