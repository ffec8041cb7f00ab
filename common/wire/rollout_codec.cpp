#include "common/wire/rollout_codec.h"

#include <cmath>

namespace irvic::wire {
namespace {

using rollout::ElementType;
using rollout::ValueCheck;

DType dtype_of(ElementType t) {
  switch (t) {
    case ElementType::F32: return proto::Tensor::FLOAT32;
    case ElementType::U8: return proto::Tensor::UINT8;
    case ElementType::I16: return proto::Tensor::INT16;
    case ElementType::I32: return proto::Tensor::INT32;
  }
  return proto::Tensor::FLOAT32;
}

template <typename T>
const void* typed(const proto::Tensor& t, const std::string& name, const std::vector<int64_t>& shape) {
  return decode_tensor<T>(t, name, shape).data;
}

void check_values(const rollout::FieldSpec& spec, const void* data, size_t count) {
  auto fail = [&](size_t i, const char* reason = "bad_value") {
    throw WireError(reason, "tensor '" + spec.name + "' has an invalid value at element " + std::to_string(i));
  };
  const auto* u8 = static_cast<const uint8_t*>(data);
  switch (spec.check) {
    case ValueCheck::None: return;
    case ValueCheck::Finite: {
      const auto* f = static_cast<const float*>(data);
      for (size_t i = 0; i < count; ++i) {
        if (!std::isfinite(f[i])) fail(i, "non_finite");
        if (f[i] < spec.min_value || f[i] > spec.max_value) fail(i, "out_of_range");
      }
      return;
    }
    case ValueCheck::Action:
      for (size_t i = 0; i < count; ++i) {
        if (u8[i] >= 7) fail(i);
      }
      return;
    case ValueCheck::Flag:
      for (size_t i = 0; i < count; ++i) {
        if (u8[i] > 1) fail(i);
      }
      return;
    case ValueCheck::Direction:
      for (size_t i = 0; i < count; ++i) {
        if (u8[i] >= 4) fail(i);
      }
      return;
    case ValueCheck::ViewCells:
      for (size_t i = 0; i + 2 < count; i += 3) {
        if (u8[i] >= 11 || u8[i + 1] >= 6 || u8[i + 2] >= 3) fail(i);
      }
      return;
    case ValueCheck::Index:
    case ValueCheck::Count: {
      const int32_t low = spec.check == ValueCheck::Count ? 1 : 0;
      const auto* v = static_cast<const int32_t*>(data);
      for (size_t i = 0; i < count; ++i) {
        if (v[i] < low || v[i] >= spec.index_bound) fail(i);
      }
      return;
    }
  }
}

}  // namespace

void encode_rollout(const rollout::Rollout& r, proto::Rollout* out) {
  out->set_param_version(r.param_version);
  out->set_num_envs(r.num_envs());
  out->set_num_steps(r.num_steps());
  out->clear_tensors();
  for (const auto& f : r.fields()) {
    auto* nt = out->add_tensors();
    nt->set_name(f.spec.name);
    encode_tensor(nt->mutable_tensor(), dtype_of(f.spec.type), rollout::full_shape(f.spec, r.num_steps(), r.num_envs()),
                  f.bytes.data());
  }
  out->clear_episodes();
  for (const auto& e : r.episodes) {
    auto* s = out->add_episodes();
    s->set_episode_return(e.episode_return);
    s->set_length(e.length);
    s->set_success(e.success);
  }
}

RolloutView validate_rollout(const proto::Rollout& r, const std::vector<rollout::FieldSpec>& specs,
                             int expected_steps, int max_envs) {
  if (r.num_steps() != expected_steps) {
    throw WireError("bad_shape", "rollout has " + std::to_string(r.num_steps()) + " steps, the run uses " +
                                     std::to_string(expected_steps));
  }
  if (r.num_envs() < 1 || r.num_envs() > max_envs) {
    throw WireError("bad_shape", "rollout has " + std::to_string(r.num_envs()) + " envs (1.." +
                                     std::to_string(max_envs) + " allowed)");
  }
  for (const auto& e : r.episodes()) {
    if (!std::isfinite(e.episode_return()) || e.length() < 0) {
      throw WireError("non_finite", "rollout carries an invalid episode summary");
    }
  }
  RolloutView v;
  v.num_steps = r.num_steps();
  v.num_envs = r.num_envs();
  for (const auto& spec : specs) {
    const proto::Tensor& t = find_tensor(r.tensors(), spec.name);
    const auto shape = rollout::full_shape(spec, v.num_steps, v.num_envs);
    const void* data = nullptr;
    switch (spec.type) {
      case ElementType::F32: data = typed<float>(t, spec.name, shape); break;
      case ElementType::U8: data = typed<uint8_t>(t, spec.name, shape); break;
      case ElementType::I16: data = typed<int16_t>(t, spec.name, shape); break;
      case ElementType::I32: data = typed<int32_t>(t, spec.name, shape); break;
    }
    size_t count = 1;
    for (int64_t d : shape) count *= static_cast<size_t>(d);
    check_values(spec, data, count);
    v.fields.push_back(data);
  }
  return v;
}

}  // namespace irvic::wire
