#pragma once
// Rollouts on the wire: the actor's arrays as raw tensors, and the learner's
// validation of what arrives against the method's field specs.
#include <vector>

#include "common/rollout/rollout.h"
#include "common/wire/tensor_codec.h"

namespace irvic::wire {

void encode_rollout(const rollout::Rollout& rollout, proto::Rollout* out);

// A validated rollout: field data in spec order, pointing into the message.
struct RolloutView {
  int num_steps = 0;
  int num_envs = 0;
  std::vector<const void*> fields;
};

// Throws WireError (reason: missing_tensor, bad_dtype, bad_shape, non_finite,
// out_of_range, bad_value) unless every spec'd field is present with shape
// [T or T+1 or -][M][trailing], M <= max_envs, and valid values.
RolloutView validate_rollout(const proto::Rollout& rollout, const std::vector<rollout::FieldSpec>& specs,
                             int expected_steps, int max_envs);

}  // namespace irvic::wire
