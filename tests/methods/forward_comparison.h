#pragma once
// Shared by the tests that hold an actor's Eigen forward against its torch
// module: observations like the encoder's and the largest difference.
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/inference/layers.h"
#include "common/models/flat_parameters.h"

namespace irvic::testing {

// Sparse 0/1 images (as the one-hot encoding), a one-hot direction, and
// position and goal entries in the encoder's ranges.
inline torch::Tensor random_observations(const env::ObservationLayout& layout, int64_t n) {
  auto obs = torch::zeros({n, layout.size});
  obs.narrow(1, layout.image_offset, layout.image_size)
      .copy_((torch::rand({n, layout.image_size}) < 0.15).to(torch::kFloat32));
  const auto dir = torch::randint(0, env::kNumDirections, {n}, torch::kLong);
  obs.narrow(1, layout.direction_offset, env::kNumDirections).scatter_(1, dir.unsqueeze(1), 1.0);
  obs.narrow(1, layout.position_offset, 2).copy_(torch::randint(1, 25, {n, 2}).to(torch::kFloat32));
  obs.narrow(1, layout.goal_offset, 2).copy_(torch::rand({n, 2}) * 2 - 1);
  return obs.contiguous();
}

// Moves every parameter away from its init (where output layers start at row
// norm 0.01 and log pi is nearly uniform), so that every layer's error shows.
inline void perturb(models::FlatParameters& params) {
  torch::NoGradGuard no_grad;
  params.values().add_(torch::randn_like(params.values()) * 0.1);
}

inline float max_abs_difference(const torch::Tensor& a, const inference::Matrix& b) {
  const auto bt = torch::from_blob(const_cast<float*>(b.data()), {b.rows(), b.cols()});
  return (a - bt).abs().max().item<float>();
}

}  // namespace irvic::testing
