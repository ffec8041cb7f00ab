#include "common/wire/checkpoint_codec.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "common/wire/tensor_codec.h"
#include "irvic/checkpoint.pb.h"

namespace irvic::wire {
namespace {

// A checkpoint file: this magic (a protobuf message never starts with a zero
// byte), the payload's length and CRC-32, both little-endian, then the payload.
constexpr char kMagic[8] = {'\0', 'I', 'R', 'V', 'C', 'K', 'P', '1'};
constexpr size_t kHeaderBytes = sizeof(kMagic) + 8 + 4;

uint32_t crc32_of(const char* data, size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes a uInt length
    const uInt chunk = static_cast<uInt>(std::min<size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<uint32_t>(crc);
}

void put_le(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

uint64_t get_le(const char* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

// Before best_by_validation: "evaluation.best" = [version (2 floats),
// env steps (2 floats), episodes, success, return, length(, rooms reached)]
// and "evaluation.best_parameters" in method_state.
void read_legacy_best(CheckpointData& d) {
  auto& state = d.method_state.arrays;
  const auto summary = std::find_if(state.begin(), state.end(), [](const auto& a) { return a.name == "evaluation.best"; });
  const auto params =
      std::find_if(state.begin(), state.end(), [](const auto& a) { return a.name == "evaluation.best_parameters"; });
  if (summary != state.end() && params != state.end() && (summary->values.size() == 8 || summary->values.size() == 9)) {
    const auto& v = summary->values;
    BestByValidation b;
    b.version = rollout::read_count(&v[0]);
    b.env_steps = rollout::read_count(&v[2]);
    b.validation.episodes = static_cast<int>(v[4]);
    b.validation.success_rate = v[5];
    b.validation.average_return = v[6];
    b.validation.episode_length = v[7];
    b.validation.rooms_reached = v.size() == 9 ? v[8] : 0.0;
    b.parameters = params->values;
    d.best_by_validation = std::move(b);
  }
  state.erase(std::remove_if(state.begin(), state.end(),
                             [](const auto& a) { return a.name == "evaluation.best" || a.name == "evaluation.best_parameters"; }),
              state.end());
}

}  // namespace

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
  for (const auto& a : d.method_state.arrays) {
    auto* nt = c.add_method_state();
    nt->set_name(a.name);
    encode_tensor(nt->mutable_tensor(), a.shape, a.values.data());
  }
  for (const auto& n : d.method_state.counts) {
    auto* p = c.add_method_counts();
    p->set_name(n.name);
    p->set_count(n.count);
  }
  for (const auto& v : d.method_state.values) {
    auto* p = c.add_method_values();
    p->set_name(v.name);
    for (double x : v.values) p->add_values(x);
  }
  c.set_config_text(d.config_text);
  for (uint64_t w : d.rng_state) c.add_rng_state(w);
  if (d.best_by_validation) {
    const BestByValidation& b = *d.best_by_validation;
    auto* p = c.mutable_best_by_validation();
    p->set_version(b.version);
    p->set_env_steps(b.env_steps);
    p->set_episodes(b.validation.episodes);
    p->set_success_rate(b.validation.success_rate);
    p->set_average_return(b.validation.average_return);
    p->set_episode_length(b.validation.episode_length);
    p->set_rooms_reached(b.validation.rooms_reached);
    encode_tensor(p->mutable_parameters(), {static_cast<int64_t>(b.parameters.size())}, b.parameters.data());
  }
  std::string payload;
  c.SerializeToString(&payload);
  std::string out(kMagic, sizeof(kMagic));
  out.reserve(kHeaderBytes + payload.size());
  put_le(out, payload.size(), 8);
  put_le(out, crc32_of(payload.data(), payload.size()), 4);
  out += payload;
  return out;
}

CheckpointData decode_checkpoint(const std::string& bytes) {
  proto::Checkpoint c;
  bool parsed = false;
  if (bytes.size() >= sizeof(kMagic) && std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) == 0) {
    if (bytes.size() < kHeaderBytes) throw WireError("truncated", "checkpoint is truncated (in its header)");
    const uint64_t length = get_le(bytes.data() + sizeof(kMagic), 8);
    const uint32_t crc = static_cast<uint32_t>(get_le(bytes.data() + sizeof(kMagic) + 8, 4));
    if (bytes.size() - kHeaderBytes != length) {
      throw WireError("truncated", "checkpoint is truncated or overlong: " + std::to_string(bytes.size() - kHeaderBytes) +
                                       " payload bytes where its header says " + std::to_string(length));
    }
    if (crc32_of(bytes.data() + kHeaderBytes, length) != crc) {
      throw WireError("checksum", "checkpoint fails its checksum (the file was altered or corrupted)");
    }
    parsed = c.ParseFromArray(bytes.data() + kHeaderBytes, static_cast<int>(length));
  } else {
    // Written before checkpoints carried a checksum: read, unverified.
    parsed = c.ParseFromString(bytes);
  }
  if (!parsed) throw WireError("undecodable", "not a checkpoint (cannot parse)");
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
    d.method_state.arrays.push_back({nt.name(), v.shape, std::vector<float>(v.data, v.data + v.numel())});
  }
  for (const auto& n : c.method_counts()) d.method_state.counts.push_back({n.name(), n.count()});
  for (const auto& v : c.method_values()) {
    d.method_state.values.push_back({v.name(), std::vector<double>(v.values().begin(), v.values().end())});
  }
  d.config_text = c.config_text();
  for (int i = 0; i < 4; ++i) d.rng_state[i] = c.rng_state(i);
  if (c.has_best_by_validation()) {
    const auto& p = c.best_by_validation();
    BestByValidation b;
    b.version = p.version();
    b.env_steps = p.env_steps();
    b.validation = {p.episodes(), p.success_rate(), p.average_return(), p.episode_length(), p.rooms_reached()};
    const auto v = decode_tensor<float>(p.parameters(), "best_by_validation.parameters", {-1});
    b.parameters.assign(v.data, v.data + v.numel());
    d.best_by_validation = std::move(b);
  } else {
    read_legacy_best(d);
  }
  return d;
}

}  // namespace irvic::wire
