#pragma once
// An option-discovery run's model as its checkpoint holds it: the agent
// (encoder + policy), option inference q, and the option count and z noise
// the run had reached.
#include <torch/torch.h>

#include <cmath>
#include <memory>
#include <string>

#include "common/methods/options/option_nets.h"
#include "common/models/flat_parameters.h"
#include "irvic/config.pb.h"

namespace irvic::heatmap {

struct OptionModel {
  proto::RunConfig config;
  std::string checkpoint;  // the file loaded
  bool diayn = false;
  int num_options = 0;     // K
  bool z_noise = false;    // z sampled around its mean (else at the mean)
  // Options decoded right more than reliable_accuracy of their latest
  // episodes when the checkpoint was written (NaN: a checkpoint without them).
  double options_reached = NAN;
  models::OptionAgent agent{nullptr};
  models::OptionInference inference{nullptr};
  std::unique_ptr<models::FlatParameters> agent_parameters, inference_parameters;

  const proto::OptionConfig& options() const { return config.method().options(); }
};

// The latest checkpoint in checkpoint_dir of the run in run_dir. Builds the
// networks, which draws from torch's generator: seed it first.
OptionModel load_option_model(const std::string& run_dir, const std::string& checkpoint_dir);

}  // namespace irvic::heatmap
