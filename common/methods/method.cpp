#include "common/methods/method.h"

#include <torch/torch.h>

#include <stdexcept>

#include "common/config/run_config.h"

#include "common/methods/goal_a2c.h"
#include "common/methods/infobot.h"
#include "common/methods/option_discovery.h"

namespace irvic::methods {

env::ObservationLayout observation_layout(const proto::RunConfig& config) {
  return env::ObservationLayout(config::env_spec(config).view_size);
}

models::GruInit gru_init(const proto::RunConfig& config) {
  return config.networks().gru_init() == proto::NetworksConfig::ORTHOGONAL ? models::GruInit::Orthogonal
                                                                          : models::GruInit::Uniform;
}

int seed_torch(uint64_t seed) {
  torch::manual_seed(seed);
  return 0;
}

std::unique_ptr<ActorPolicy> make_actor_policy(const proto::RunConfig& config, int num_envs, uint64_t seed,
                                               const bonus::FrozenModel* frozen) {
  switch (config.method().method_case()) {
    case proto::MethodConfig::kGoal:
      return std::make_unique<GoalActorPolicy>(config, num_envs, seed, frozen);
    case proto::MethodConfig::kOptions:
      return std::make_unique<OptionActorPolicy>(config, num_envs, seed);
    case proto::MethodConfig::kInfobot:
      return std::make_unique<InfoBotActorPolicy>(config, num_envs, seed);
    case proto::MethodConfig::METHOD_NOT_SET:
      break;
  }
  throw std::invalid_argument("config field method: no method chosen");
}

std::unique_ptr<LearnerMethod> make_learner_method(const proto::RunConfig& config) {
  switch (config.method().method_case()) {
    case proto::MethodConfig::kGoal:
      return std::make_unique<GoalLearner>(config);
    case proto::MethodConfig::kOptions:
      return std::make_unique<OptionLearner>(config);
    case proto::MethodConfig::kInfobot:
      return std::make_unique<InfoBotLearner>(config);
    case proto::MethodConfig::METHOD_NOT_SET:
      break;
  }
  throw std::invalid_argument("config field method: no method chosen");
}

}  // namespace irvic::methods
