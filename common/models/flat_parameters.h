#pragma once
// A module's parameters moved into one contiguous buffer, with gradients as
// views of a second one. Broadcasting, checkpointing, clipping and the
// optimizer then each touch a single tensor instead of one per parameter.
#include <torch/torch.h>

#include <string>
#include <vector>

namespace irvic::models {

class FlatParameters {
 public:
  // Call once the module is fully built and initialized.
  explicit FlatParameters(torch::nn::Module& module);

  torch::Tensor& values() { return values_; }
  torch::Tensor& grads() { return grads_; }
  int64_t size() const { return values_.numel(); }
  const float* data() const { return values_.data_ptr<float>(); }

  // "name[shape];..." of every parameter, to check that both ends agree.
  const std::string& signature() const { return signature_; }

  void zero_grad() { grads_.zero_(); }
  // Scales the gradient to norm <= max_norm; returns the norm before.
  float clip_grad_norm(float max_norm);
  // The same per top-level submodule ("network"), each clipped on its own;
  // returns their norms before clipping, in module order.
  std::vector<float> clip_grad_norm_per_network(float max_norm);
  // Copies `n` floats (must equal size()) into the parameters.
  void load(const float* data, int64_t n);
  // The entries of `buffer` (one float per parameter, e.g. an optimizer's
  // moment) that belong to `param`, one of these parameters, shaped like it.
  torch::Tensor entries_of(torch::Tensor& buffer, const torch::Tensor& param);

 private:
  struct Range {
    int64_t offset;
    int64_t size;
  };
  torch::Tensor values_;
  torch::Tensor grads_;
  std::string signature_;
  std::vector<Range> networks_;
};

// RMSprop (PyTorch's update rule, no momentum, not centered) on one flat buffer.
class FlatRmsProp {
 public:
  FlatRmsProp(FlatParameters& params, double lr, double alpha, double eps);
  void step();
  torch::Tensor& square_avg() { return square_avg_; }
  void set_lr(double lr) { lr_ = lr; }
  double lr() const { return lr_; }

 private:
  FlatParameters& params_;
  double lr_, alpha_, eps_;
  torch::Tensor square_avg_;
};

// Adam (PyTorch's update rule, no weight decay, no amsgrad) on one flat buffer.
class FlatAdam {
 public:
  FlatAdam(FlatParameters& params, double lr, double eps, double beta1 = 0.9, double beta2 = 0.999);
  void step();
  torch::Tensor& exp_avg() { return exp_avg_; }
  torch::Tensor& exp_avg_sq() { return exp_avg_sq_; }
  int64_t& steps() { return steps_; }

 private:
  FlatParameters& params_;
  double lr_, eps_, beta1_, beta2_;
  torch::Tensor exp_avg_, exp_avg_sq_;
  int64_t steps_ = 0;
};

}  // namespace irvic::models
