#pragma once
// The observation trunk every network has its own copy of: conv 3x3 (16,
// padding 1) -> ReLU -> conv 2x2 (32) -> ReLU -> conv 2x2 (64) -> ReLU ->
// flatten -> Linear(out). On a 3x3 view the convs end at 1x1x64.
#include <torch/torch.h>

namespace irvic::models {

class ConvTrunkImpl : public torch::nn::Module {
 public:
  ConvTrunkImpl(int in_channels, int view_size, int out_features);
  // image: [N, C, V, V] -> [N, out_features]
  torch::Tensor forward(const torch::Tensor& image);
  int out_features() const { return out_features_; }

 private:
  torch::nn::Conv2d conv1_{nullptr}, conv2_{nullptr}, conv3_{nullptr};
  torch::nn::Linear fc_{nullptr};
  int out_features_;
};
TORCH_MODULE(ConvTrunk);

}  // namespace irvic::models
