#pragma once
// The InfoBot transfer bonus: KL(p(z | h_t, goal) || N(0, I)) of a frozen
// InfoBot, whose recurrent state h_t runs over each env's episode.
#include <torch/torch.h>

#include <memory>

#include "common/bonus/state_bonus.h"
#include "common/methods/infobot/infobot_net.h"
#include "common/models/flat_parameters.h"

namespace irvic::bonus {

class InfoBotBonus final : public StateBonusModel {
 public:
  InfoBotBonus(const FrozenModel& frozen, const env::ObservationLayout& layout);
  void compute(const float* obs, int n, float* out) override;
  void score_final(const float* obs, const int* env_index, int k, float* out) override;
  void start_episodes(const float* obs, const uint8_t* starting, int n) override;
  void reset_episodes(const uint8_t* starting, int n) override;

 private:
  env::ObservationLayout layout_;
  models::InfoBotNet net_{nullptr};
  std::unique_ptr<models::FlatParameters> params_;
  torch::Tensor state_;  // [n, hidden]
};

}  // namespace irvic::bonus
