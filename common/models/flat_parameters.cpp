#include "common/models/flat_parameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace irvic::models {

FlatParameters::FlatParameters(torch::nn::Module& module) {
  const auto named = module.named_parameters(true);
  int64_t total = 0;
  for (const auto& p : named) total += p.value().numel();
  values_ = torch::zeros({total});
  grads_ = torch::zeros({total});
  std::ostringstream sig;
  int64_t offset = 0;
  torch::NoGradGuard no_grad;
  std::string network;
  for (const auto& p : named) {
    const std::string top = p.key().substr(0, p.key().find('.'));
    if (networks_.empty() || top != network) {
      networks_.push_back({offset, 0});
      network = top;
    }
    networks_.back().size += p.value().numel();
    torch::Tensor param = p.value();
    const int64_t n = param.numel();
    torch::Tensor value_view = values_.narrow(0, offset, n).view(param.sizes());
    value_view.copy_(param);
    param.set_data(value_view);
    param.mutable_grad() = grads_.narrow(0, offset, n).view(param.sizes());
    sig << p.key() << param.sizes() << ";";
    offset += n;
  }
  signature_ = sig.str();
}

torch::Tensor FlatParameters::entries_of(torch::Tensor& buffer, const torch::Tensor& param) {
  const int64_t offset = param.data_ptr<float>() - values_.data_ptr<float>();
  if (offset < 0 || offset + param.numel() > size() || buffer.numel() != size()) {
    throw std::logic_error("FlatParameters::entries_of: the parameter or the buffer is not this flat buffer's");
  }
  return buffer.narrow(0, offset, param.numel()).view(param.sizes());
}

float FlatParameters::clip_grad_norm(float max_norm) {
  torch::NoGradGuard no_grad;
  const float norm = grads_.norm().item<float>();
  if (std::isfinite(norm) && norm > max_norm) grads_.mul_(max_norm / (norm + 1e-6f));
  return norm;
}

std::vector<float> FlatParameters::clip_grad_norm_per_network(float max_norm) {
  torch::NoGradGuard no_grad;
  std::vector<float> norms;
  for (const Range& r : networks_) {
    auto g = grads_.narrow(0, r.offset, r.size);
    const float norm = g.norm().item<float>();
    if (std::isfinite(norm) && norm > max_norm) g.mul_(max_norm / (norm + 1e-6f));
    norms.push_back(norm);
  }
  return norms;
}

void FlatParameters::load(const float* data, int64_t n) {
  if (n != size()) {
    throw std::invalid_argument("parameter buffer has " + std::to_string(n) + " floats, the model needs " +
                                std::to_string(size()));
  }
  std::memcpy(values_.data_ptr<float>(), data, sizeof(float) * static_cast<size_t>(n));
}

FlatRmsProp::FlatRmsProp(FlatParameters& params, double lr, double alpha, double eps)
    : params_(params), lr_(lr), alpha_(alpha), eps_(eps), square_avg_(torch::zeros_like(params.values())) {}

void FlatRmsProp::step() {
  torch::NoGradGuard no_grad;
  const torch::Tensor& g = params_.grads();
  square_avg_.mul_(alpha_).addcmul_(g, g, 1.0 - alpha_);
  params_.values().addcdiv_(g, square_avg_.sqrt().add_(eps_), -lr_);
}

FlatAdam::FlatAdam(FlatParameters& params, double lr, double eps, double beta1, double beta2)
    : params_(params),
      lr_(lr),
      eps_(eps),
      beta1_(beta1),
      beta2_(beta2),
      exp_avg_(torch::zeros_like(params.values())),
      exp_avg_sq_(torch::zeros_like(params.values())) {}

void FlatAdam::step() {
  torch::NoGradGuard no_grad;
  ++steps_;
  const torch::Tensor& g = params_.grads();
  exp_avg_.mul_(beta1_).add_(g, 1.0 - beta1_);
  exp_avg_sq_.mul_(beta2_).addcmul_(g, g, 1.0 - beta2_);
  const double bias1 = 1.0 - std::pow(beta1_, static_cast<double>(steps_));
  const double bias2 = 1.0 - std::pow(beta2_, static_cast<double>(steps_));
  const torch::Tensor denom = (exp_avg_sq_.sqrt() / std::sqrt(bias2)).add_(eps_);
  params_.values().addcdiv_(exp_avg_, denom, -lr_ / bias1);
}

}  // namespace irvic::models
