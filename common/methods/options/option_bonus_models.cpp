#include "common/methods/options/option_bonus_models.h"

#include <cstring>
#include <stdexcept>

#include "common/bonus/memoized_bonus.h"
#include "common/config/run_config.h"
#include "common/models/option_measures.h"

namespace irvic::bonus {

OptionModelBonus::OptionModelBonus(const FrozenModel& frozen, const env::ObservationLayout& layout)
    : layout_(layout) {
  if (!frozen.source.method().has_options()) {
    throw std::invalid_argument("the frozen model is not an option-discovery model (its run's method is not options)");
  }
  const auto& oc = frozen.source.method().options();
  const int source_view = config::env_spec(frozen.source).view_size;
  if (source_view != layout.view_size) {
    throw std::invalid_argument("the frozen encoder was trained on a " + std::to_string(source_view) + "x" +
                                std::to_string(source_view) + " view, this run uses " +
                                std::to_string(layout.view_size) + "x" + std::to_string(layout.view_size));
  }
  max_options_ = oc.max_options();
  num_options_ = frozen_option_count(frozen);
  if (num_options_ > max_options_) throw std::invalid_argument("frozen model: more options than slots");
  agent_ = models::OptionAgent(layout, oc.hidden(), oc.z_dim(), oc.max_options(), oc.policy_init_scale());
  params_ = std::make_unique<models::FlatParameters>(*agent_);
  if ("options:" + params_->signature() != frozen.signature) {
    throw std::invalid_argument("the frozen model's parameters (" + frozen.signature.substr(0, 60) +
                                "...) do not match the network its config builds");
  }
  params_->load(frozen.parameters.data(), static_cast<int64_t>(frozen.parameters.size()));
  for (auto& p : agent_->parameters()) p.set_requires_grad(false);
  option_one_hots_ = torch::eye(num_options_);
  for (const auto& a : frozen.state) {
    if (a.name == "bonus_scale" && a.values.size() == 1) scale_ = a.values[0];
  }
}

models::Gaussian OptionModelBonus::option_codes(const torch::Tensor& obs) {
  const int64_t n = obs.size(0);
  // The GRU input is [trunk(x), direction, one-hot omega]: the trunk runs once
  // per observation and only the option slots differ.
  const auto base = agent_->encoder->inputs(obs, torch::zeros({n, max_options_}));
  const int64_t width = base.size(1);
  auto inputs = base.unsqueeze(1).expand({n, num_options_, width}).clone();
  inputs.narrow(2, width - max_options_, num_options_).add_(option_one_hots_);
  const auto flat = inputs.view({n * num_options_, width});
  const auto state = agent_->encoder->gru()->step(flat, torch::zeros({n * num_options_, agent_->encoder->hidden()}));
  const models::Gaussian g = agent_->encoder->head(state);
  return {g.mu.view({n, num_options_, -1}), g.sigma.view({n, num_options_, -1})};
}

void OptionInformationBonus::compute(const float* obs, int n, float* out) {
  torch::InferenceMode inference;
  const auto x = torch::from_blob(const_cast<float*>(obs), {n, layout_.size});
  const auto kl = (scale_ * models::kl_to_standard_normal(option_codes(x)).mean(1)).contiguous();  // [n]
  std::memcpy(out, kl.data_ptr<float>(), sizeof(float) * static_cast<size_t>(n));
}

void DiaynBonus::compute(const float* obs, int n, float* out) {
  torch::InferenceMode inference;
  const auto x = torch::from_blob(const_cast<float*>(obs), {n, layout_.size});
  const auto z = option_codes(x).mu;  // [n, K, z]: DIAYN's z is deterministic
  const auto features = agent_->policy->features(x);
  const auto f = features.unsqueeze(1).expand({n, num_options_, features.size(1)}).reshape({n * num_options_, -1});
  const auto log_pi =
      torch::log_softmax(agent_->policy->logits(f, z.reshape({n * num_options_, -1})), -1).view({n, num_options_, -1});
  const auto kl = (scale_ * models::kl_to_option_mixture(log_pi).mean(1)).contiguous();
  std::memcpy(out, kl.data_ptr<float>(), sizeof(float) * static_cast<size_t>(n));
}

std::unique_ptr<StateBonusModel> make_option_bonus_model(const proto::BonusConfig& config, const FrozenModel& frozen,
                                                         const env::ObservationLayout& layout) {
  const bool diayn_model = frozen.source.method().has_options() &&
                           frozen.source.method().options().objective() == proto::OptionConfig::DIAYN;
  if (config.kind() == proto::BonusConfig::DIAYN) {
    if (!diayn_model) throw std::invalid_argument("the DIAYN bonus needs a DIAYN pretraining run");
    return std::make_unique<MemoizedStateBonus>(std::make_unique<DiaynBonus>(frozen, layout), layout.size);
  }
  if (config.kind() == proto::BonusConfig::IRVIC && diayn_model) {
    throw std::invalid_argument("the IRVIC bonus needs an IR-VIC (or VIC) pretraining run, not DIAYN");
  }
  return std::make_unique<MemoizedStateBonus>(std::make_unique<OptionInformationBonus>(frozen, layout), layout.size);
}

}  // namespace irvic::bonus
