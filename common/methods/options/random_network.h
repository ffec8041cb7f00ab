#pragma once
// The RANDOM_NETWORK transfer bonus's model: an untrained option encoder,
// scored as the IRVIC bonus is (OptionInformationBonus). Torch-free header.
#include "common/bonus/frozen_model.h"
#include "common/env/encoding.h"
#include "irvic/config.pb.h"

namespace irvic::bonus {

// What the learner serves for RANDOM_NETWORK: an untrained option encoder of
// the configured sizes, initialized from random_seed.
FrozenModel make_random_option_encoder(const proto::BonusConfig& config, int view_size);

// Sets the model's "bonus_scale" so that its mean b over `observations`
// ([n][layout size]) is 1; returns that scale.
float rescale_to_unit_mean(FrozenModel& model, const proto::BonusConfig& config, const float* observations, int n,
                           const env::ObservationLayout& layout);

}  // namespace irvic::bonus
