#pragma once
// The frozen-model bonuses of shared/design/algorithm.md section 4, all z at
// its mean and the encoder run on the single current observation from a zero
// GRU state:
//   OptionInformationBonus  IR-VIC (and the random network): mean over the K
//                           options of KL(p(z | omega, x) || N(0, I))
//   DiaynBonus              mean over omega of KL(pi(. | x, omega) || mixture)
#include <torch/torch.h>

#include <memory>

#include "common/bonus/state_bonus.h"
#include "common/methods/options/option_nets.h"
#include "common/models/flat_parameters.h"

namespace irvic::bonus {

class OptionModelBonus : public StateBonusModel {
 protected:
  OptionModelBonus(const FrozenModel& frozen, const env::ObservationLayout& layout);
  // Encoder outputs for every (observation, option): Gaussian [n, K, z].
  models::Gaussian option_codes(const torch::Tensor& obs);

  env::ObservationLayout layout_;
  int max_options_;
  int num_options_;
  float scale_ = 1.0f;  // the frozen model's "bonus_scale", 1 when it has none
  torch::Tensor option_one_hots_;  // [K, K]: added to the option slots of the GRU input
  models::OptionAgent agent_{nullptr};
  std::unique_ptr<models::FlatParameters> params_;
};

class OptionInformationBonus final : public OptionModelBonus {
 public:
  OptionInformationBonus(const FrozenModel& frozen, const env::ObservationLayout& layout)
      : OptionModelBonus(frozen, layout) {}
  void compute(const float* obs, int n, float* out) override;
};

class DiaynBonus final : public OptionModelBonus {
 public:
  DiaynBonus(const FrozenModel& frozen, const env::ObservationLayout& layout) : OptionModelBonus(frozen, layout) {}
  void compute(const float* obs, int n, float* out) override;
};

// The IRVIC, DIAYN or RANDOM_NETWORK bonus (config.kind()) from a frozen
// option model (memoized: each is a function of the single observation).
std::unique_ptr<StateBonusModel> make_option_bonus_model(const proto::BonusConfig& config, const FrozenModel& frozen,
                                                         const env::ObservationLayout& layout);

}  // namespace irvic::bonus
