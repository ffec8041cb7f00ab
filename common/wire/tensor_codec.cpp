#include "common/wire/tensor_codec.h"

#include <cmath>
#include <cstring>

namespace irvic::wire {
namespace {

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

}  // namespace

size_t dtype_size(DType dtype) {
  switch (dtype) {
    case proto::Tensor::FLOAT32: return 4;
    case proto::Tensor::INT32: return 4;
    case proto::Tensor::UINT8: return 1;
    case proto::Tensor::INT16: return 2;
    case proto::Tensor::FLOAT64: return 8;
    case proto::Tensor::INT64: return 8;
  }
  return 0;
}

void encode_tensor(proto::Tensor* out, DType dtype, const std::vector<int64_t>& shape, const void* data) {
  size_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) throw std::invalid_argument("encode_tensor: negative dimension");
    n *= static_cast<size_t>(d);
  }
  out->set_dtype(dtype);
  out->clear_shape();
  for (int64_t d : shape) out->add_shape(d);
  out->set_data(static_cast<const char*>(data), n * dtype_size(dtype));
}

template <typename T>
TensorView<T> decode_tensor(const proto::Tensor& t, const std::string& name, const std::vector<int64_t>& expected) {
  if (!t.has_dtype() || t.dtype() != DTypeOf<T>::value) {
    throw WireError("bad_dtype", "tensor '" + name + "': dtype " + std::to_string(t.dtype()) + ", expected " +
                                     std::to_string(DTypeOf<T>::value));
  }
  TensorView<T> v;
  v.shape.assign(t.shape().begin(), t.shape().end());
  uint64_t n = 1;
  for (int64_t d : v.shape) {
    if (d < 0 || d > (int64_t{1} << 40)) throw WireError("bad_shape", "tensor '" + name + "': bad dimension");
    n *= static_cast<uint64_t>(d);
    if (n > (uint64_t{1} << 40)) throw WireError("bad_shape", "tensor '" + name + "': too many elements");
  }
  if (t.data().size() != n * sizeof(T)) {
    throw WireError("bad_shape", "tensor '" + name + "': " + std::to_string(t.data().size()) + " bytes for shape " +
                                     shape_text(v.shape));
  }
  if (!expected.empty()) {
    bool ok = expected.size() == v.shape.size();
    for (size_t i = 0; ok && i < expected.size(); ++i) ok = expected[i] < 0 || expected[i] == v.shape[i];
    if (!ok) {
      throw WireError("bad_shape", "tensor '" + name + "': shape " + shape_text(v.shape) + ", expected " +
                                       shape_text(expected));
    }
  }
  // Protobuf keeps bytes fields in std::string, whose buffer is suitably
  // aligned for every dtype here (operator new alignment).
  v.data = reinterpret_cast<const T*>(t.data().data());
  return v;
}

template TensorView<float> decode_tensor(const proto::Tensor&, const std::string&, const std::vector<int64_t>&);
template TensorView<double> decode_tensor(const proto::Tensor&, const std::string&, const std::vector<int64_t>&);
template TensorView<int32_t> decode_tensor(const proto::Tensor&, const std::string&, const std::vector<int64_t>&);
template TensorView<int16_t> decode_tensor(const proto::Tensor&, const std::string&, const std::vector<int64_t>&);
template TensorView<uint8_t> decode_tensor(const proto::Tensor&, const std::string&, const std::vector<int64_t>&);
template TensorView<int64_t> decode_tensor(const proto::Tensor&, const std::string&, const std::vector<int64_t>&);

void require_finite(const TensorView<float>& view, const std::string& name) {
  const int64_t n = view.numel();
  for (int64_t i = 0; i < n; ++i) {
    if (!std::isfinite(view.data[i])) {
      throw WireError("non_finite", "tensor '" + name + "' has a non-finite value at element " + std::to_string(i));
    }
  }
}

const proto::Tensor& find_tensor(const google::protobuf::RepeatedPtrField<proto::NamedTensor>& tensors,
                                 const std::string& name) {
  for (const auto& t : tensors) {
    if (t.name() == name) return t.tensor();
  }
  throw WireError("missing_tensor", "tensor '" + name + "' is missing");
}

}  // namespace irvic::wire
