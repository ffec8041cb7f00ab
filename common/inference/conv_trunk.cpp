#include "common/inference/conv_trunk.h"

#include <cstdint>
#include <cstring>
#include <utility>

namespace irvic::inference {

ConvTrunk::ConvTrunk(int in_channels, int view_size, int out_features)
    : out_features_(out_features),
      image_floats_(static_cast<int64_t>(in_channels) * view_size * view_size),
      conv1_(in_channels, 16, 3, 1, view_size, Conv2d::InputOrder::ChannelMajor),
      conv2_(16, 32, 2, 0, conv1_.out_side(), Conv2d::InputOrder::PositionMajor),
      conv3_(32, 64, 2, 0, conv2_.out_side(), Conv2d::InputOrder::PositionMajor) {}

void ConvTrunk::read(ParameterReader& reader) {
  conv1_.read(reader);
  conv2_.read(reader);
  conv3_.read(reader);
  const int64_t C = conv3_.out_channels(), P = conv3_.positions();
  Linear fc;
  fc.read(reader, C * P, out_features_);
  // torch flattens [C, side, side] channel-major; conv3 here writes [P, C].
  fc_.weight.resize(out_features_, C * P);
  for (int64_t c = 0; c < C; ++c) {
    for (int64_t p = 0; p < P; ++p) fc_.weight.col(p * C + c) = fc.weight.col(c * P + p);
  }
  fc_.bias = fc.bias;
}

void ConvTrunk::describe(SignatureBuilder& signature, const std::string& name) const {
  for (const auto& [conv, label] : {std::pair{&conv1_, ".conv1"}, {&conv2_, ".conv2"}, {&conv3_, ".conv3"}}) {
    signature.conv(name + label, conv->in_channels(), conv->out_channels(), conv->kernel());
  }
  signature.linear(name + ".fc", static_cast<int64_t>(conv3_.out_channels()) * conv3_.positions(), out_features_);
}

int64_t ConvTrunk::gather_distinct(const float* image, int64_t n, int64_t stride) {
  const size_t bytes = static_cast<size_t>(image_floats_) * sizeof(float);
  size_t table = 16;
  while (table < 2 * static_cast<size_t>(n)) table *= 2;
  slots_.assign(table, -1);
  inverse_.resize(static_cast<size_t>(n));
  distinct_images_.resize(static_cast<size_t>(n * image_floats_));
  int64_t distinct = 0;
  for (int64_t b = 0; b < n; ++b) {
    const float* row = image + b * stride;
    // Four independent multiply-xor lanes over the row's words (one chain
    // would wait on each multiply), folded at the end.
    uint64_t lane[4] = {1, 2, 3, 4};
    const auto* words = reinterpret_cast<const uint32_t*>(row);
    int64_t i = 0;
    for (; i + 4 <= image_floats_; i += 4) {
      for (int k = 0; k < 4; ++k) lane[k] = (lane[k] ^ words[i + k]) * 0x9E3779B97F4A7C15ull;
    }
    for (; i < image_floats_; ++i) lane[0] = (lane[0] ^ words[i]) * 0x9E3779B97F4A7C15ull;
    uint64_t h = lane[0] ^ (lane[1] >> 7) ^ (lane[2] << 11) ^ (lane[3] >> 19);
    h ^= h >> 29;
    size_t slot = static_cast<size_t>(h) & (table - 1);
    while (slots_[slot] >= 0 &&
           std::memcmp(distinct_images_.data() + slots_[slot] * image_floats_, row, bytes) != 0) {
      slot = (slot + 1) & (table - 1);
    }
    if (slots_[slot] < 0) {
      std::memcpy(distinct_images_.data() + distinct * image_floats_, row, bytes);
      slots_[slot] = distinct++;
    }
    inverse_[static_cast<size_t>(b)] = slots_[slot];
  }
  return distinct;
}

void ConvTrunk::forward(const float* image, int64_t n, int64_t stride, Matrix& y) {
  const int64_t distinct = gather_distinct(image, n, stride);
  if (distinct == n) {
    forward_all(image, n, stride, y);
    return;
  }
  forward_all(distinct_images_.data(), distinct, image_floats_, distinct_y_);
  y.resize(n, out_features_);
  for (int64_t b = 0; b < n; ++b) y.row(b) = distinct_y_.row(inverse_[static_cast<size_t>(b)]);
}

void ConvTrunk::forward_all(const float* image, int64_t n, int64_t stride, Matrix& y) {
  conv1_.forward(image, n, stride, a1_);
  a1_ = a1_.cwiseMax(0.0f);
  conv2_.forward(a1_.data(), n, a1_.size() / n, a2_);
  a2_ = a2_.cwiseMax(0.0f);
  conv3_.forward(a2_.data(), n, a2_.size() / n, a3_);
  a3_ = a3_.cwiseMax(0.0f);
  // [N * P, C] is [N, P * C] in memory.
  fc_.forward(ConstMatrixMap(a3_.data(), n, a3_.size() / n), y);
}

}  // namespace irvic::inference
