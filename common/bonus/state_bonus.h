#pragma once
// b(s) of the exploration bonus from a frozen model, on a batch of
// observations. Torch stays behind this interface.
#include <memory>

#include "common/bonus/frozen_model.h"
#include "common/env/encoding.h"

namespace irvic::bonus {

class StateBonusModel {
 public:
  virtual ~StateBonusModel() = default;
  // obs [n][layout size] -> out [n]
  virtual void compute(const float* obs, int n, float* out) = 0;
};

// The model behind config.kind() (IRVIC, DIAYN, RANDOM_NETWORK) from the frozen
// model the learner served; nullptr for the kinds without one.
std::unique_ptr<StateBonusModel> make_state_bonus_model(const proto::BonusConfig& config, const FrozenModel* frozen,
                                                        const env::ObservationLayout& layout);

// What the learner serves for RANDOM_NETWORK: an untrained option encoder of
// the configured sizes, initialized from random_seed.
FrozenModel make_random_option_encoder(const proto::BonusConfig& config, int view_size);

}  // namespace irvic::bonus
