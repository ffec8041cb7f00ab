#include "common/methods/method.h"

#include "common/config/run_config.h"

namespace irvic::methods {

env::ObservationLayout observation_layout(const proto::RunConfig& config) {
  return env::ObservationLayout(config::env_spec(config).view_size);
}

models::GruInit gru_init(const proto::RunConfig& config) {
  return config.networks().gru_init() == proto::NetworksConfig::ORTHOGONAL ? models::GruInit::Orthogonal
                                                                          : models::GruInit::Uniform;
}

}  // namespace irvic::methods
