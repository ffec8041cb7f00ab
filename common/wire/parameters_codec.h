#pragma once
// Versioned parameters on the wire: one flat float32 tensor plus named state
// arrays (the method's schedule state: option count, beta, ...).
#include <string>
#include <utility>
#include <vector>

#include "common/wire/tensor_codec.h"

namespace irvic::wire {

struct NamedFloats {
  std::string name;
  std::vector<int64_t> shape;
  const float* data;
  size_t size;
};

void encode_parameters(proto::Parameters* out, uint64_t version, const std::string& signature, const float* flat,
                       int64_t size, const std::vector<NamedFloats>& state);
// The same without the flat values: they are in the learner's shared memory.
void encode_parameter_notice(proto::Parameters* out, uint64_t version, const std::string& signature,
                             const std::vector<NamedFloats>& state);

struct DecodedParameters {
  uint64_t version = 0;
  std::string signature;
  TensorView<float> flat;  // empty when in_shared_memory
  bool in_shared_memory = false;
  std::vector<NamedFloats> state;
};

// Throws WireError on a malformed message or non-finite values.
DecodedParameters decode_parameters(const proto::Parameters& p);

}  // namespace irvic::wire
