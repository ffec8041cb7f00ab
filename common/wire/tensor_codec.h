#pragma once
// Tensors on the wire: raw little-endian bytes with dtype and shape, never
// per-element encoding. Decoding validates sizes and returns views into the
// message (no copy).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "irvic/wire.pb.h"

namespace irvic::wire {

using DType = proto::Tensor::DType;

// A decoded message field that does not match what the reader expects.
class WireError : public std::runtime_error {
 public:
  WireError(std::string reason, const std::string& what) : std::runtime_error(what), reason_(std::move(reason)) {}
  // A short counter name ("bad_shape", "non_finite", ...).
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

size_t dtype_size(DType dtype);

template <typename T>
struct DTypeOf;
template <> struct DTypeOf<float> { static constexpr DType value = proto::Tensor::FLOAT32; };
template <> struct DTypeOf<double> { static constexpr DType value = proto::Tensor::FLOAT64; };
template <> struct DTypeOf<int32_t> { static constexpr DType value = proto::Tensor::INT32; };
template <> struct DTypeOf<int16_t> { static constexpr DType value = proto::Tensor::INT16; };
template <> struct DTypeOf<uint8_t> { static constexpr DType value = proto::Tensor::UINT8; };
template <> struct DTypeOf<int64_t> { static constexpr DType value = proto::Tensor::INT64; };

void encode_tensor(proto::Tensor* out, DType dtype, const std::vector<int64_t>& shape, const void* data);

template <typename T>
void encode_tensor(proto::Tensor* out, const std::vector<int64_t>& shape, const T* data) {
  encode_tensor(out, DTypeOf<T>::value, shape, data);
}

// A typed view of a tensor inside a decoded message.
template <typename T>
struct TensorView {
  const T* data = nullptr;
  std::vector<int64_t> shape;
  int64_t numel() const {
    int64_t n = 1;
    for (int64_t d : shape) n *= d;
    return n;
  }
};

// Checks dtype, the byte count against the shape, and (where given) the
// shape itself; -1 in `expected_shape` accepts any size on that axis.
template <typename T>
TensorView<T> decode_tensor(const proto::Tensor& t, const std::string& name,
                            const std::vector<int64_t>& expected_shape = {});

// Throws WireError("non_finite") if any element is NaN or infinite.
void require_finite(const TensorView<float>& view, const std::string& name);

// The tensor named `name` in a list of named tensors; throws WireError("missing_tensor").
const proto::Tensor& find_tensor(const google::protobuf::RepeatedPtrField<proto::NamedTensor>& tensors,
                                 const std::string& name);

}  // namespace irvic::wire
