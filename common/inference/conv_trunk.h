#pragma once
// models::ConvTrunk's forward in Eigen: conv 3x3 (16, pad 1) -> ReLU -> conv
// 2x2 (32) -> ReLU -> conv 2x2 (64) -> ReLU -> flatten -> Linear(out).
#include <cstdint>
#include <string>

#include "common/inference/layers.h"

namespace irvic::inference {

class ConvTrunk {
 public:
  ConvTrunk() = default;
  ConvTrunk(int in_channels, int view_size, int out_features);
  void read(ParameterReader& reader);
  // Its parameters as models::ConvTrunk registers them under `name`.
  void describe(SignatureBuilder& signature, const std::string& name) const;
  // N images [in_channels, V, V] channel-major, env b's at image + b * stride
  // -> y [N, out_features]
  void forward(const float* image, int64_t n, int64_t stride, Matrix& y);

 private:
  int out_features_ = 0;
  Conv2d conv1_, conv2_, conv3_;
  Linear fc_;  // columns reordered to conv3's position-major output
  Matrix a1_, a2_, a3_;
};

}  // namespace irvic::inference
