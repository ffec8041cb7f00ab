#include "common/models/observation.h"

namespace irvic::models {

ObservationParts split_observation(const torch::Tensor& obs, const env::ObservationLayout& layout) {
  const int64_t n = obs.size(0);
  const int v = layout.view_size;
  ObservationParts p;
  p.image = obs.narrow(1, layout.image_offset, layout.image_size).view({n, env::kCellChannels, v, v});
  p.direction = obs.narrow(1, layout.direction_offset, env::kNumDirections);
  p.position = obs.narrow(1, layout.position_offset, 2);
  p.goal = obs.narrow(1, layout.goal_offset, 2);
  return p;
}

}  // namespace irvic::models
