#pragma once
#include <vector>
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
  // Runs once per distinct image of the batch: the envs of a small world
  // mostly see a few views (on FourRooms about a quarter of 64 envs' views are distinct).
  void forward(const float* image, int64_t n, int64_t stride, Matrix& y);

 private:
  // The trunk on n images at image + b * stride.
  void forward_all(const float* image, int64_t n, int64_t stride, Matrix& y);
  // Packs the distinct images of the batch into distinct_images_ and sets
  // inverse_[b] to env b's row among them; returns how many there are.
  int64_t gather_distinct(const float* image, int64_t n, int64_t stride);

  int out_features_ = 0;
  int64_t image_floats_ = 0;
  Conv2d conv1_, conv2_, conv3_;
  Linear fc_;  // columns reordered to conv3's position-major output
  Matrix a1_, a2_, a3_;
  // Reused by every batch (no allocation per step once grown).
  std::vector<float> distinct_images_;
  std::vector<int64_t> inverse_;
  std::vector<int64_t> slots_;  // open-addressing hash table of distinct rows (-1: empty)
  Matrix distinct_y_;
};

}  // namespace irvic::inference
