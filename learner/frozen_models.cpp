#include "learner/frozen_models.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <stdexcept>

#include "common/config/run_config.h"
#include "common/env/seed_streams.h"
#include "common/env/vector_env.h"
#include "common/methods/learner_registry.h"
#include "common/methods/options/random_network.h"
#include "common/methods/registry.h"
#include "common/sampling/sampler.h"
#include "learner/checkpoints.h"
#include "learner/run_paths.h"

namespace irvic::learner {

std::optional<bonus::FrozenModel> load_frozen_model(const proto::RunConfig& config) {
  if (!config.method().has_goal()) return std::nullopt;
  const proto::BonusConfig& b = config.method().goal().bonus();
  const int view_size = config::env_spec(config).view_size;
  std::optional<bonus::FrozenModel> model;
  switch (b.kind()) {
    case proto::BonusConfig::NONE:
    case proto::BonusConfig::COUNT:
    case proto::BonusConfig::HEURISTIC:
      return std::nullopt;
    case proto::BonusConfig::RANDOM_NETWORK: {
      model = bonus::make_random_option_encoder(b, view_size);
      if (b.random_rescale()) {
        // States of the transfer env: 20 uniformly random steps in 256 training layouts.
        env::VectorEnv envs(sampling::vector_env_options(config, 256, config::layout_choice(config),
                                                         env::seed_streams::random_network_rescale_envs(config.seed())));
        envs.reset_all();
        env::Rng rng(env::seed_streams::random_network_rescale_actions(config.seed()));
        std::vector<int32_t> actions(256);
        std::vector<float> observations;
        for (int t = 0; t < 20; ++t) {
          for (auto& a : actions) a = static_cast<int32_t>(rng.below(env::kNumActions));
          envs.step(actions.data());
          for (int i = 0; i < 256; ++i) {
            const float* o = envs.step_end_observation(i);
            observations.insert(observations.end(), o, o + envs.observation_size());
          }
        }
        const float scale = bonus::rescale_to_unit_mean(*model, b, observations.data(), 256 * 20,
                                                        env::ObservationLayout(view_size));
        spdlog::info("random network bonus rescaled by {:.4g} to a mean of 1 over 5120 states", scale);
      }
      break;
    }
    case proto::BonusConfig::IRVIC:
    case proto::BonusConfig::DIAYN:
    case proto::BonusConfig::INFOBOT: {
      const std::string run = b.pretrained_run();
      const RunPaths paths(run);
      const std::string artifact_dir = paths.artifact();
      if (!std::filesystem::exists(paths.config()) || !std::filesystem::is_directory(artifact_dir)) {
        throw std::runtime_error("method.goal.bonus.pretrained_run: " + run +
                                 " is not a finished pretraining run (it needs config.pbtxt and artifact/); "
                                 "run the pretraining first (tools/run_experiment.py pretraining NAME)");
      }
      bonus::FrozenModel m;
      m.source = config::load_run_config(paths.config());
      const methods::MethodEntry& source = methods::method_entry(methods::bonus_source_method(b.kind()));
      if (m.source.method().method_case() != source.method) {
        throw std::runtime_error("method.goal.bonus.pretrained_run: " + run + " is not an " + source.label + " run");
      }
      const methods::LearnerEntry& learner_side = methods::learner_entry(source.method);
      if (!learner_side.frozen_state) {
        throw std::logic_error(std::string("the ") + source.label + " method serves no bonus");
      }
      std::string path;
      auto ckpt = load_latest_checkpoint(artifact_dir, &path);
      if (!ckpt) throw std::runtime_error("method.goal.bonus.pretrained_run: no readable checkpoint in " + artifact_dir);
      m.signature = ckpt->model_signature;
      m.parameters = std::move(ckpt->parameters);
      m.state = learner_side.frozen_state(m.source, ckpt->method_state);
      model = std::move(m);
      break;
    }
  }
  // Built once here so that an unusable model fails the learner, not every actor.
  methods::make_state_bonus_model(b, &*model, env::ObservationLayout(view_size));
  return model;
}

}  // namespace irvic::learner
