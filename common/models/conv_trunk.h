#pragma once
// The observation trunk every network has its own copy of: conv 3x3 (16,
// padding 1) -> ReLU -> conv 2x2 (32) -> ReLU -> conv 2x2 (64) -> ReLU ->
// flatten -> Linear(out). On a 3x3 view the convs end at 1x1x64.
#include <torch/torch.h>

#include <array>
#include <vector>

namespace irvic::models {

// A convolution over one fixed input size written out as the dense matrix of
// the linear map it is, [out C*H*W, in C*H*W]. With autograd it is built in
// the graph on every call; without, it is cached and rebuilt from the conv's
// weights whenever they differ from the ones it was built from (compared by
// value: parameters loaded into a flat buffer do not bump their version
// counters).
class DenseConv {
 public:
  DenseConv() = default;
  DenseConv(const torch::nn::Conv2d& conv, int64_t in_side, int64_t padding);
  // x: [N, in C*H*W] (channel-major, as flatten(1) orders it) -> [N, out C*H*W]
  torch::Tensor forward(const torch::Tensor& x);

 private:
  struct Matrix {
    torch::Tensor weight, bias;
  };
  Matrix build() const;

  torch::nn::Conv2d conv_{nullptr};
  std::vector<int64_t> matrix_sizes_;
  Matrix cached_;
  torch::Tensor matrix_positions_, weight_indices_, bias_indices_;
  std::vector<float> built_weight_, built_bias_;
};

class ConvTrunkImpl : public torch::nn::Module {
 public:
  ConvTrunkImpl(int in_channels, int view_size, int out_features);
  // image: [N, C, V, V] -> [N, out_features]
  torch::Tensor forward(const torch::Tensor& image);
  int out_features() const { return out_features_; }

 private:
  // forward() without its deduplication of large batches.
  torch::Tensor features(const torch::Tensor& image);

  torch::nn::Conv2d conv1_{nullptr}, conv2_{nullptr}, conv3_{nullptr};
  torch::nn::Linear fc_{nullptr};
  int out_features_;
  // On a 3x3 view (every step of the paper's runs) the convs run as three
  // GEMMs, where oneDNN's setup per call dominated: without autograd the
  // trunk took 127-131 -> 74-77 us per 32-env batch; with it, forward and
  // backward of a 384-observation update 3.8 -> 2.0 ms. Larger views keep the
  // convs (the dense matrices grow with the square of the view's area).
  bool dense_ = false;
  std::array<DenseConv, 3> dense_convs_;
};
TORCH_MODULE(ConvTrunk);

}  // namespace irvic::models
