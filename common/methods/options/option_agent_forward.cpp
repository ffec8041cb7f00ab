#include "common/methods/options/option_agent_forward.h"

#include "common/env/geometry.h"

namespace irvic::inference {
namespace {
constexpr int kHeadWidth = 128;  // option_nets.cpp's encoder head and policy layer
}  // namespace

OptionAgentForward::OptionAgentForward(const env::ObservationLayout& layout, int hidden, int z_dim, int max_options)
    : layout_(layout),
      hidden_(hidden),
      z_dim_(z_dim),
      max_options_(max_options),
      encoder_trunk_(env::kCellChannels, layout.view_size, hidden),
      policy_trunk_(env::kCellChannels, layout.view_size, hidden) {}

void OptionAgentForward::load(const float* flat, int64_t n) {
  ParameterReader reader(flat, n, "option agent");
  encoder_trunk_.read(reader);
  gru_.read(reader, hidden_ + env::kNumDirections + max_options_, hidden_);
  head_hidden_.read(reader, hidden_, kHeadWidth);
  mu_.read(reader, kHeadWidth, z_dim_);
  std_.read(reader, kHeadWidth, z_dim_);
  policy_trunk_.read(reader);
  const int64_t policy_in = hidden_ + env::kNumDirections + z_dim_;
  actor_hidden_.read(reader, policy_in, kHeadWidth);
  actor_out_.read(reader, kHeadWidth, env::kNumActions);
  reader.skip(policy_in * kHeadWidth + kHeadWidth + kHeadWidth + 1);  // the critic
  reader.finish();
}

void OptionAgentForward::step(const float* obs, int64_t n, const Matrix& options, Matrix& h, const float* noise,
                              Matrix& log_probs) {
  const ConstMatrixMap x(obs, n, layout_.size);
  const float* image = obs + layout_.image_offset;
  const auto direction = x.middleCols(layout_.direction_offset, env::kNumDirections);

  encoder_trunk_.forward(image, n, layout_.size, trunk_out_);
  gru_in_.resize(n, hidden_ + env::kNumDirections + max_options_);
  gru_in_ << trunk_out_, direction, options;
  gru_.step(gru_in_, h);
  head_hidden_.forward(h, u_);
  u_ = u_.array().tanh();
  mu_.forward(u_, mu_out_);
  std_.forward(u_, std_out_);
  softplus_std(std_out_);

  policy_trunk_.forward(image, n, layout_.size, trunk_out_);
  policy_in_.resize(n, hidden_ + env::kNumDirections + z_dim_);
  policy_in_.leftCols(hidden_) = trunk_out_;
  policy_in_.middleCols(hidden_, env::kNumDirections) = direction;
  const ConstMatrixMap eps(noise, n, z_dim_);
  policy_in_.rightCols(z_dim_) = mu_out_.array() + std_out_.array() * eps.array();
  actor_hidden_.forward(policy_in_, actor_hidden_out_);
  actor_hidden_out_ = actor_hidden_out_.array().tanh();
  actor_out_.forward(actor_hidden_out_, log_probs);
  log_softmax_rows(log_probs);
}

}  // namespace irvic::inference
