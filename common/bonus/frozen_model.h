#pragma once
// A model that never changes during a run (the pretrained encoder behind an
// exploration bonus), as the learner serves it to actors when they join.
#include <string>
#include <vector>

#include "common/rollout/named_array.h"
#include "irvic/config.pb.h"

namespace irvic::bonus {

struct FrozenModel {
  proto::RunConfig source;           // the config that built it (its pretraining run)
  std::string signature;             // layout of `parameters`, checked by whoever loads them
  std::vector<float> parameters;     // flat, as the pretraining learner held them
  std::vector<rollout::NamedArray> state;  // "options": {K}, the learned option count
};

// The learned option count K the model was frozen with.
int frozen_option_count(const FrozenModel& model);

}  // namespace irvic::bonus
