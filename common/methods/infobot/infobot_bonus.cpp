#include "common/methods/infobot/infobot_bonus.h"

#include <cstring>
#include <stdexcept>

#include "common/config/run_config.h"
#include "common/models/option_measures.h"

namespace irvic::bonus {

InfoBotBonus::InfoBotBonus(const FrozenModel& frozen, const env::ObservationLayout& layout) : layout_(layout) {
  if (!frozen.source.method().has_infobot()) {
    throw std::invalid_argument("the INFOBOT bonus needs an InfoBot pretraining run (its method is not infobot)");
  }
  const int source_view = config::env_spec(frozen.source).view_size;
  if (source_view != layout.view_size) {
    throw std::invalid_argument("the frozen InfoBot was trained on a " + std::to_string(source_view) + "x" +
                                std::to_string(source_view) + " view, this run uses " +
                                std::to_string(layout.view_size) + "x" + std::to_string(layout.view_size));
  }
  const auto& c = frozen.source.method().infobot();
  net_ = models::InfoBotNet(layout, c.hidden(), c.z_dim());
  params_ = std::make_unique<models::FlatParameters>(*net_);
  if ("infobot:" + params_->signature() != frozen.signature) {
    throw std::invalid_argument("the frozen InfoBot's parameters do not match the network its config builds");
  }
  params_->load(frozen.parameters.data(), static_cast<int64_t>(frozen.parameters.size()));
  for (auto& p : net_->parameters()) p.set_requires_grad(false);
}

void InfoBotBonus::start_episodes(const float* obs, const uint8_t* starting, int n) {
  torch::InferenceMode inference;
  if (!state_.defined() || state_.size(0) != n) state_ = torch::zeros({n, net_->hidden()});
  std::vector<int64_t> rows;
  for (int i = 0; i < n; ++i) {
    if (starting[i]) rows.push_back(i);
  }
  if (rows.empty()) return;
  const auto index = torch::tensor(rows);
  const auto x = torch::from_blob(const_cast<float*>(obs), {n, layout_.size}).index_select(0, index);
  const auto h = net_->gru()->step(net_->features(x), torch::zeros({static_cast<int64_t>(rows.size()), net_->hidden()}));
  state_.index_copy_(0, index, h);
}

void InfoBotBonus::score_final(const float* obs, const int* env_index, int k, float* out) {
  torch::InferenceMode inference;
  if (k == 0) return;
  const auto rows = torch::from_blob(const_cast<int*>(env_index), {k}, torch::kInt32).to(torch::kLong);
  const auto x = torch::from_blob(const_cast<float*>(obs), {k, layout_.size});
  const auto h = net_->gru()->step(net_->features(x), state_.index_select(0, rows));
  const auto kl = models::kl_to_standard_normal(net_->encode(h, net_->goal(x))).contiguous();
  std::memcpy(out, kl.data_ptr<float>(), sizeof(float) * static_cast<size_t>(k));
}

void InfoBotBonus::reset_episodes(const uint8_t* starting, int n) {
  torch::InferenceMode inference;
  if (!state_.defined() || state_.size(0) != n) state_ = torch::zeros({n, net_->hidden()});
  for (int i = 0; i < n; ++i) {
    if (starting[i]) state_[i].zero_();
  }
}

void InfoBotBonus::compute(const float* obs, int n, float* out) {
  torch::InferenceMode inference;
  if (!state_.defined() || state_.size(0) != n) state_ = torch::zeros({n, net_->hidden()});
  const auto x = torch::from_blob(const_cast<float*>(obs), {n, layout_.size});
  state_ = net_->gru()->step(net_->features(x), state_);
  const auto kl = models::kl_to_standard_normal(net_->encode(state_, net_->goal(x))).contiguous();
  std::memcpy(out, kl.data_ptr<float>(), sizeof(float) * static_cast<size_t>(n));
}

}  // namespace irvic::bonus
