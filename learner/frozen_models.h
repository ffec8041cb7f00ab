#pragma once
// The frozen model behind a transfer run's exploration bonus, which the
// learner loads once and serves to every actor that joins.
#include <optional>

#include "common/bonus/frozen_model.h"

namespace irvic::learner {

// IRVIC / DIAYN / INFOBOT: the artifact of method.goal.bonus.pretrained_run
// (its artifact/ checkpoint, its config.pbtxt and, for options, its learned
// option count);
// RANDOM_NETWORK: an untrained encoder; nullopt for the other kinds. Throws
// with what to fix when the pretraining run is missing or unusable.
std::optional<bonus::FrozenModel> load_frozen_model(const proto::RunConfig& config);

}  // namespace irvic::learner
