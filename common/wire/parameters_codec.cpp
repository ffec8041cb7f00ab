#include "common/wire/parameters_codec.h"

namespace irvic::wire {

namespace {

// Everything but the flat values.
void encode_version_and_state(proto::Parameters* out, uint64_t version, const std::string& signature,
                              const std::vector<NamedFloats>& state) {
  out->set_version(version);
  out->set_model_signature(signature);
  out->clear_state();
  for (const auto& s : state) {
    auto* nt = out->add_state();
    nt->set_name(s.name);
    encode_tensor(nt->mutable_tensor(), s.shape, s.data);
  }
}

}  // namespace

void encode_parameters(proto::Parameters* out, uint64_t version, const std::string& signature, const float* flat,
                       int64_t size, const std::vector<NamedFloats>& state) {
  encode_version_and_state(out, version, signature, state);
  out->clear_flat_in_shared_memory();
  encode_tensor(out->mutable_flat(), {size}, flat);
}

void encode_parameter_notice(proto::Parameters* out, uint64_t version, const std::string& signature,
                             const std::vector<NamedFloats>& state) {
  encode_version_and_state(out, version, signature, state);
  out->clear_flat();
  out->set_flat_in_shared_memory(true);
}

DecodedParameters decode_parameters(const proto::Parameters& p) {
  DecodedParameters d;
  d.version = p.version();
  d.signature = p.model_signature();
  d.in_shared_memory = p.flat_in_shared_memory();
  if (d.in_shared_memory && p.has_flat()) {
    throw WireError("bad_parameters", "parameters both in shared memory and in the message");
  }
  if (!d.in_shared_memory) {
    d.flat = decode_tensor<float>(p.flat(), "parameters", {-1});
    require_finite(d.flat, "parameters");
  }
  for (const auto& nt : p.state()) {
    const auto v = decode_tensor<float>(nt.tensor(), nt.name());
    require_finite(v, nt.name());
    d.state.push_back({nt.name(), v.shape, v.data, static_cast<size_t>(v.numel())});
  }
  return d;
}

}  // namespace irvic::wire
