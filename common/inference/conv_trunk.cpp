#include "common/inference/conv_trunk.h"

#include <utility>

namespace irvic::inference {

ConvTrunk::ConvTrunk(int in_channels, int view_size, int out_features)
    : out_features_(out_features),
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

void ConvTrunk::forward(const float* image, int64_t n, int64_t stride, Matrix& y) {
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
