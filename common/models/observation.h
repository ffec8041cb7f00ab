#pragma once
// Views into a batch of encoded observations (common/env/encoding.h).
#include <torch/torch.h>

#include "common/env/encoding.h"

namespace irvic::models {

struct ObservationParts {
  torch::Tensor image;      // [N, 20, V, V]
  torch::Tensor direction;  // [N, 4]
  torch::Tensor position;   // [N, 2] raw cell coordinates
  torch::Tensor goal;       // [N, 2] (goal - agent) / 25
};

// obs: [N, layout.size] (contiguous); the parts are views, no copy.
ObservationParts split_observation(const torch::Tensor& obs, const env::ObservationLayout& layout);

}  // namespace irvic::models
