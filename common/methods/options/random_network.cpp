#include "common/methods/options/random_network.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/methods/options/option_bonus_models.h"
#include "common/methods/options/option_nets.h"
#include "common/models/flat_parameters.h"

namespace irvic::bonus {

FrozenModel make_random_option_encoder(const proto::BonusConfig& config, int view_size) {
  FrozenModel m;
  auto* oc = m.source.mutable_method()->mutable_options();
  oc->set_hidden(config.random_hidden());
  oc->set_z_dim(config.random_z_dim());
  m.source.mutable_env()->set_view_size(view_size);
  m.source.mutable_env()->set_goal(false);
  m.source.set_name("random-network");
  torch::manual_seed(config.random_seed());
  const env::ObservationLayout layout(view_size);
  models::OptionAgent agent(layout, oc->hidden(), oc->z_dim(), oc->max_options(), oc->policy_init_scale());
  models::FlatParameters params(*agent);
  m.signature = "options:" + params.signature();
  m.parameters.assign(params.data(), params.data() + params.size());
  m.state.push_back({"options", {1}, {static_cast<float>(config.random_options())}});
  return m;
}

float rescale_to_unit_mean(FrozenModel& model, const proto::BonusConfig& config, const float* observations, int n,
                           const env::ObservationLayout& layout) {
  model.state.erase(std::remove_if(model.state.begin(), model.state.end(),
                                   [](const rollout::NamedArray& a) { return a.name == "bonus_scale"; }),
                    model.state.end());
  auto bonus = make_option_bonus_model(config, model, layout);
  std::vector<float> b(static_cast<size_t>(n));
  bonus->compute(observations, n, b.data());
  double mean = 0.0;
  for (float v : b) mean += v;
  mean /= n;
  if (!(mean > 0.0) || !std::isfinite(mean)) throw std::runtime_error("the random network's bonus is 0 everywhere");
  const auto scale = static_cast<float>(1.0 / mean);
  model.state.push_back({"bonus_scale", {1}, {scale}});
  return scale;
}

}  // namespace irvic::bonus
