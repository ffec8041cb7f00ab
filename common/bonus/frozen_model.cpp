#include "common/bonus/frozen_model.h"

#include <stdexcept>

namespace irvic::bonus {

int frozen_option_count(const FrozenModel& model) {
  const auto& k = rollout::find_array(model.state, "options").values;
  if (k.size() != 1 || !(k[0] >= 1)) throw std::invalid_argument("frozen model: bad option count");
  return static_cast<int>(k[0]);
}

}  // namespace irvic::bonus
