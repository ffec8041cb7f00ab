#include "common/methods/options/option_bonus_models.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/bonus/memoized_bonus.h"
#include "common/config/run_config.h"
#include "common/env/geometry.h"

namespace irvic::bonus {
namespace {
const proto::OptionConfig& option_config(const FrozenModel& frozen) {
  if (!frozen.source.method().has_options()) {
    throw std::invalid_argument("the frozen model is not an option-discovery model (its run's method is not options)");
  }
  return frozen.source.method().options();
}
}  // namespace

OptionModelBonus::OptionModelBonus(const FrozenModel& frozen, const env::ObservationLayout& layout)
    : layout_(layout),
      num_options_(frozen_option_count(frozen)),
      forward_(layout, option_config(frozen).hidden(), option_config(frozen).z_dim(),
               option_config(frozen).max_options()) {
  const int source_view = config::env_spec(frozen.source).view_size;
  if (source_view != layout.view_size) {
    throw std::invalid_argument("the frozen encoder was trained on a " + std::to_string(source_view) + "x" +
                                std::to_string(source_view) + " view, this run uses " +
                                std::to_string(layout.view_size) + "x" + std::to_string(layout.view_size));
  }
  if (num_options_ > forward_.max_options()) throw std::invalid_argument("frozen model: more options than slots");
  if ("options:" + forward_.signature() != frozen.signature) {
    throw std::invalid_argument("the frozen model's parameters (" + frozen.signature.substr(0, 60) +
                                "...) do not match the network its config builds");
  }
  forward_.load(frozen.parameters.data(), static_cast<int64_t>(frozen.parameters.size()));
  for (const auto& a : frozen.state) {
    if (a.name == "bonus_scale" && a.values.size() == 1) scale_ = a.values[0];
  }
}

void OptionModelBonus::option_codes(const float* obs, int n) { forward_.first_step_codes(obs, n, num_options_, mu_, sigma_); }

void OptionInformationBonus::compute(const float* obs, int n, float* out) {
  option_codes(obs, n);
  kl_.resize(static_cast<size_t>(n) * num_options_);
  inference::kl_to_standard_normal(mu_, sigma_, kl_.data());  // [n * K]
  for (int i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::VectorXf> per_option(kl_.data() + static_cast<size_t>(i) * num_options_, num_options_);
    out[i] = scale_ * per_option.mean();
  }
}

void DiaynBonus::compute(const float* obs, int n, float* out) {
  option_codes(obs, n);
  forward_.policy_log_probs(obs, n, num_options_, mu_, log_pi_);  // DIAYN's z is deterministic: z = mu
  const int K = num_options_;
  const float log_k = std::log(static_cast<float>(K));
  for (int i = 0; i < n; ++i) {
    const auto log_pi = log_pi_.middleRows(static_cast<int64_t>(i) * K, K);  // [K, A]
    // log of the mixture over options, (1/K) sum_omega pi(a | x, omega), per action.
    Eigen::Matrix<float, 1, env::kNumActions> log_mixture;
    for (int64_t a = 0; a < env::kNumActions; ++a) {
      const float m = log_pi.col(a).maxCoeff();
      log_mixture(a) = m + std::log((log_pi.col(a).array() - m).exp().sum()) - log_k;
    }
    double kl_sum = 0.0;
    for (int omega = 0; omega < K; ++omega) {
      kl_sum += (log_pi.row(omega).array().exp() * (log_pi.row(omega).array() - log_mixture.array())).sum();
    }
    out[i] = scale_ * static_cast<float>(kl_sum / K);
  }
}

std::unique_ptr<StateBonusModel> make_option_bonus_model(const proto::BonusConfig& config, const FrozenModel& frozen,
                                                         const env::ObservationLayout& layout) {
  const bool diayn_model = frozen.source.method().has_options() &&
                           frozen.source.method().options().objective() == proto::OptionConfig::DIAYN;
  if (config.kind() == proto::BonusConfig::DIAYN) {
    if (!diayn_model) throw std::invalid_argument("the DIAYN bonus needs a DIAYN pretraining run");
    return std::make_unique<MemoizedStateBonus>(std::make_unique<DiaynBonus>(frozen, layout), layout.size,
                                                view_and_direction_floats(layout));
  }
  if (config.kind() == proto::BonusConfig::IRVIC && diayn_model) {
    throw std::invalid_argument("the IRVIC bonus needs an IR-VIC (or VIC) pretraining run, not DIAYN");
  }
  return std::make_unique<MemoizedStateBonus>(std::make_unique<OptionInformationBonus>(frozen, layout), layout.size,
                                              view_and_direction_floats(layout));
}

}  // namespace irvic::bonus
