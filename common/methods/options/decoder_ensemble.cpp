#include "common/methods/options/decoder_ensemble.h"

#include <cstring>
#include <stdexcept>

namespace irvic::methods {

torch::Tensor ensemble_disagreement(const torch::Tensor& log_q) {
  // p log p with p = 0 (masked slots, log -inf) taken as 0.
  auto plogp = [](const torch::Tensor& p, const torch::Tensor& logp) {
    return torch::where(p > 0, p * logp, torch::zeros_like(p));
  };
  const auto q = log_q.exp();                                      // [M, B, K]
  const auto mean_entropy = -plogp(q, log_q).sum(-1).mean(0);      // [B]
  const auto q_mean = q.mean(0);                                   // [B, K]
  const auto entropy_of_mean = -plogp(q_mean, q_mean.log()).sum(-1);
  return (entropy_of_mean - mean_entropy).clamp_min(0);  // >= 0 up to rounding
}

DecoderEnsemble::DecoderEnsemble(int members, int hidden, int max_options, double lr, double eps) {
  if (members < 2) throw std::invalid_argument("DecoderEnsemble: needs at least 2 members");
  members_ = torch::nn::ModuleList();
  for (int m = 0; m < members; ++m) {
    decoders_.emplace_back(2, hidden, max_options);  // each from its own draw of the initialization
    members_->push_back(decoders_.back());
  }
  params_ = std::make_unique<models::FlatParameters>(*members_);
  optimizer_ = std::make_unique<models::FlatAdam>(*params_, lr, eps);
}

torch::Tensor DecoderEnsemble::log_q(const torch::Tensor& start, const torch::Tensor& final_position, int k) {
  std::vector<torch::Tensor> per_member;
  for (auto& d : decoders_) per_member.push_back(models::masked_log_softmax(d->logits({start, final_position}), k));
  return torch::stack(per_member);
}

torch::Tensor DecoderEnsemble::loss(const torch::Tensor& log_q, const torch::Tensor& options) const {
  const int64_t M = log_q.size(0), B = log_q.size(1);
  return -log_q.gather(-1, options.view({1, B, 1}).expand({M, B, 1})).mean();
}

void swap_decoder_rows(models::OptionInference& decoder, models::FlatParameters& params, models::FlatAdam& adam,
                       int option, int slot) {
  torch::NoGradGuard no_grad;
  auto named = decoder->named_parameters();
  for (const char* name : {"out.weight", "out.bias"}) {
    torch::Tensor p = named[name];
    for (const auto& t : {p, params.entries_of(adam.exp_avg(), p), params.entries_of(adam.exp_avg_sq(), p)}) {
      models::swap_option_slices(t, 0, option, slot);
    }
  }
}

void DecoderEnsemble::swap_option_rows(int option, int slot) {
  for (auto& d : decoders_) swap_decoder_rows(d, *params_, *optimizer_, option, slot);
}

void DecoderEnsemble::save(rollout::MethodState& s) const {
  s.add_array("decoder_ensemble.parameters", params_->data(), params_->size());
  s.add_array("decoder_ensemble.adam.exp_avg", optimizer_->exp_avg().data_ptr<float>(), params_->size());
  s.add_array("decoder_ensemble.adam.exp_avg_sq", optimizer_->exp_avg_sq().data_ptr<float>(), params_->size());
  s.add_count("decoder_ensemble.adam.steps", static_cast<uint64_t>(optimizer_->steps()));
}

void DecoderEnsemble::restore(const rollout::MethodState& s) {
  auto copy_into = [&](const std::string& name, torch::Tensor& t) {
    const auto* a = s.find_array(name);
    if (!a) {
      throw std::invalid_argument("checkpoint: no '" + name +
                                  "': it is of a run without method.options.disagreement_bonus; resume it with the "
                                  "bonus at 0, or start a new run");
    }
    if (static_cast<int64_t>(a->values.size()) != t.numel()) {
      throw std::invalid_argument("checkpoint entry " + name +
                                  " does not match the ensemble (another disagreement_members?)");
    }
    std::memcpy(t.data_ptr<float>(), a->values.data(), sizeof(float) * a->values.size());
  };
  copy_into("decoder_ensemble.parameters", params_->values());
  copy_into("decoder_ensemble.adam.exp_avg", optimizer_->exp_avg());
  copy_into("decoder_ensemble.adam.exp_avg_sq", optimizer_->exp_avg_sq());
  optimizer_->steps() = static_cast<int64_t>(s.count("decoder_ensemble.adam.steps"));
}

}  // namespace irvic::methods
