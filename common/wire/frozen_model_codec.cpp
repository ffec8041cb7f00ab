#include "common/wire/frozen_model_codec.h"

#include "common/wire/parameters_codec.h"

namespace irvic::wire {

void encode_frozen_model(const bonus::FrozenModel& model, proto::FrozenModel* out) {
  *out->mutable_source() = model.source;
  std::vector<NamedFloats> state;
  for (const auto& a : model.state) state.push_back({a.name, a.shape, a.values.data(), a.values.size()});
  encode_parameters(out->mutable_parameters(), 0, model.signature, model.parameters.data(),
                    static_cast<int64_t>(model.parameters.size()), state);
}

bonus::FrozenModel decode_frozen_model(const proto::FrozenModel& message) {
  const DecodedParameters d = decode_parameters(message.parameters());
  if (d.in_shared_memory) throw WireError("bad_parameters", "a frozen model must carry its parameters");
  bonus::FrozenModel m;
  m.source = message.source();
  m.signature = d.signature;
  m.parameters.assign(d.flat.data, d.flat.data + d.flat.numel());
  for (const auto& s : d.state) m.state.push_back({s.name, s.shape, std::vector<float>(s.data, s.data + s.size)});
  return m;
}

}  // namespace irvic::wire
