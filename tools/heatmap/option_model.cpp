#include "tools/heatmap/option_model.h"

#include <stdexcept>

#include "common/config/run_config.h"
#include "common/env/encoding.h"
#include "common/methods/options/option_schedules.h"
#include "learner/checkpoints.h"
#include "learner/run_paths.h"

namespace irvic::heatmap {

OptionModel load_option_model(const std::string& run_dir, const std::string& checkpoint_dir) {
  OptionModel m;
  m.config = config::load_run_config(learner::RunPaths(run_dir).config());
  if (!m.config.method().has_options()) throw std::runtime_error(run_dir + " is not an option-discovery run");
  const auto& oc = m.options();
  auto ckpt = learner::load_latest_checkpoint(checkpoint_dir, &m.checkpoint);
  if (!ckpt) throw std::runtime_error("no checkpoint in " + checkpoint_dir);
  m.diayn = oc.objective() == proto::OptionConfig::DIAYN;
  const env::ObservationLayout layout(config::env_spec(m.config).view_size);
  m.agent = models::OptionAgent(layout, oc.hidden(), oc.z_dim(), oc.max_options());
  m.agent_parameters = std::make_unique<models::FlatParameters>(*m.agent);
  m.agent_parameters->load(ckpt->parameters.data(), static_cast<int64_t>(ckpt->parameters.size()));
  m.inference = models::OptionInference(m.diayn ? 1 : 2, 128, oc.max_options());
  m.inference_parameters = std::make_unique<models::FlatParameters>(*m.inference);
  const auto& q = ckpt->method_state.array("inference.parameters").values;
  m.inference_parameters->load(q.data(), static_cast<int64_t>(q.size()));
  methods::OptionCurriculum curriculum(oc);
  curriculum.restore(ckpt->method_state);
  methods::BetaSchedule beta(oc);
  beta.restore(ckpt->method_state);
  m.num_options = curriculum.num_options();
  m.z_noise = beta.noise_on();
  if (ckpt->method_state.find_values("decoding.option_0")) {
    int reached = 0;
    for (int k = 0; k < m.num_options; ++k) {
      const auto& w = ckpt->method_state.values_of("decoding.option_" + std::to_string(k));
      double right = 0.0;
      for (const double x : w) right += x;
      reached += !w.empty() && right / static_cast<double>(w.size()) > oc.reliable_accuracy();
    }
    m.options_reached = reached;
  }
  return m;
}

}  // namespace irvic::heatmap
