#pragma once
// The frozen-model bonuses of shared/design/algorithm.md section 4, all z at
// its mean and the encoder run on the single current observation from a zero
// GRU state:
//   OptionInformationBonus  IR-VIC (and the random network): mean over the K
//                           options of KL(p(z | omega, x) || N(0, I))
//   DiaynBonus              mean over omega of KL(pi(. | x, omega) || mixture)
// In Eigen, on the actors' forward of the option agent (torch-free; the
// LibTorch modules' values within 1e-5, pinned by option_bonus_models_test).
#include <memory>
#include <vector>

#include "common/bonus/state_bonus.h"
#include "common/methods/options/option_agent_forward.h"
#include "irvic/config.pb.h"

namespace irvic::bonus {

class OptionModelBonus : public StateBonusModel {
 protected:
  OptionModelBonus(const FrozenModel& frozen, const env::ObservationLayout& layout);
  // The encoder's Gaussian for every (observation, option) into mu_, sigma_:
  // row i * K + omega, [n * K, z].
  void option_codes(const float* obs, int n);

  env::ObservationLayout layout_;
  int num_options_;
  float scale_ = 1.0f;  // the frozen model's "bonus_scale", 1 when it has none
  inference::OptionAgentForward forward_;
  inference::Matrix mu_, sigma_;
};

class OptionInformationBonus final : public OptionModelBonus {
 public:
  OptionInformationBonus(const FrozenModel& frozen, const env::ObservationLayout& layout)
      : OptionModelBonus(frozen, layout) {}
  void compute(const float* obs, int n, float* out) override;

 private:
  std::vector<float> kl_;  // [n * K]
};

class DiaynBonus final : public OptionModelBonus {
 public:
  DiaynBonus(const FrozenModel& frozen, const env::ObservationLayout& layout) : OptionModelBonus(frozen, layout) {}
  void compute(const float* obs, int n, float* out) override;

 private:
  inference::Matrix log_pi_;  // [n * K, kNumActions]
};

// The IRVIC, DIAYN or RANDOM_NETWORK bonus (config.kind()) from a frozen
// option model (memoized: each is a function of the single observation).
std::unique_ptr<StateBonusModel> make_option_bonus_model(const proto::BonusConfig& config, const FrozenModel& frozen,
                                                         const env::ObservationLayout& layout);

}  // namespace irvic::bonus
