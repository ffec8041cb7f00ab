#include "common/models/conv_trunk.h"

#include "common/models/init.h"

namespace irvic::models {

ConvTrunkImpl::ConvTrunkImpl(int in_channels, int view_size, int out_features) : out_features_(out_features) {
  namespace nn = torch::nn;
  conv1_ = register_module("conv1", nn::Conv2d(nn::Conv2dOptions(in_channels, 16, 3).padding(1)));
  conv2_ = register_module("conv2", nn::Conv2d(nn::Conv2dOptions(16, 32, 2)));
  conv3_ = register_module("conv3", nn::Conv2d(nn::Conv2dOptions(32, 64, 2)));
  const int side = view_size - 2;  // 3x3 (pad 1) keeps V; each 2x2 takes one off
  fc_ = register_module("fc", nn::Linear(64 * side * side, out_features));
  init_conv_orthogonal(conv1_);
  init_conv_orthogonal(conv2_);
  init_conv_orthogonal(conv3_);
  init_linear_normalized_rows(fc_);
}

torch::Tensor ConvTrunkImpl::forward(const torch::Tensor& image) {
  auto x = torch::relu(conv1_(image));
  x = torch::relu(conv2_(x));
  x = torch::relu(conv3_(x));
  return fc_(x.flatten(1));
}

}  // namespace irvic::models
