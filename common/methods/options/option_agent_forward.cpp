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

std::string OptionAgentForward::signature() const {
  SignatureBuilder s;
  encoder_trunk_.describe(s, "encoder.trunk");
  s.gru("encoder.gru", hidden_ + env::kNumDirections + max_options_, hidden_);
  s.linear("encoder.hidden", hidden_, kHeadWidth);
  s.linear("encoder.mu", kHeadWidth, z_dim_);
  s.linear("encoder.std", kHeadWidth, z_dim_);
  policy_trunk_.describe(s, "policy.trunk");
  const int64_t policy_in = hidden_ + env::kNumDirections + z_dim_;
  s.linear("policy.actor_hidden", policy_in, kHeadWidth);
  s.linear("policy.actor_out", kHeadWidth, env::kNumActions);
  s.linear("policy.critic_hidden", policy_in, kHeadWidth);
  s.linear("policy.critic_out", kHeadWidth, 1);
  return s.str();
}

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

void OptionAgentForward::head(const Matrix& h, Matrix& mu, Matrix& sigma) {
  head_hidden_.forward(h, u_);
  u_ = u_.array().tanh();
  mu_.forward(u_, mu);
  std_.forward(u_, sigma);
  softplus_std(sigma);
}

void OptionAgentForward::policy(Matrix& log_probs) {
  actor_hidden_.forward(policy_in_, actor_hidden_out_);
  actor_hidden_out_ = actor_hidden_out_.array().tanh();
  actor_out_.forward(actor_hidden_out_, log_probs);
  log_softmax_rows(log_probs);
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
  head(h, mu_out_, std_out_);

  policy_trunk_.forward(image, n, layout_.size, trunk_out_);
  policy_in_.resize(n, hidden_ + env::kNumDirections + z_dim_);
  policy_in_.leftCols(hidden_) = trunk_out_;
  policy_in_.middleCols(hidden_, env::kNumDirections) = direction;
  const ConstMatrixMap eps(noise, n, z_dim_);
  policy_in_.rightCols(z_dim_) = mu_out_.array() + std_out_.array() * eps.array();
  policy(log_probs);
}

void OptionAgentForward::tile_features(const float* obs, int64_t n, int k, int64_t width, Matrix& out) const {
  const ConstMatrixMap x(obs, n, layout_.size);
  out.setZero(n * k, width);
  for (int64_t i = 0; i < n; ++i) {
    for (int omega = 0; omega < k; ++omega) {
      auto row = out.row(i * k + omega);
      row.head(hidden_) = trunk_out_.row(i);
      row.segment(hidden_, env::kNumDirections) = x.row(i).segment(layout_.direction_offset, env::kNumDirections);
    }
  }
}

void OptionAgentForward::first_step_codes(const float* obs, int64_t n, int k, Matrix& mu, Matrix& sigma) {
  // The trunk runs once per observation; only the option slot differs.
  encoder_trunk_.forward(obs + layout_.image_offset, n, layout_.size, trunk_out_);
  tile_features(obs, n, k, hidden_ + env::kNumDirections + max_options_, gru_in_);
  for (int64_t r = 0; r < n * k; ++r) gru_in_(r, hidden_ + env::kNumDirections + r % k) = 1.0f;
  first_state_.setZero(n * k, hidden_);
  gru_.step(gru_in_, first_state_);
  head(first_state_, mu, sigma);
}

void OptionAgentForward::policy_log_probs(const float* obs, int64_t n, int k, const Matrix& z, Matrix& log_probs) {
  policy_trunk_.forward(obs + layout_.image_offset, n, layout_.size, trunk_out_);
  tile_features(obs, n, k, hidden_ + env::kNumDirections + z_dim_, policy_in_);
  policy_in_.rightCols(z_dim_) = z;
  policy(log_probs);
}

}  // namespace irvic::inference
