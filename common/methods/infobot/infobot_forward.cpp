#include "common/methods/infobot/infobot_forward.h"

#include "common/env/geometry.h"

namespace irvic::inference {
namespace {
constexpr int kHeadWidth = 128;  // infobot_net.cpp's z-encoder and actor layers
}

InfoBotForward::InfoBotForward(const env::ObservationLayout& layout, int hidden, int z_dim)
    : layout_(layout), hidden_(hidden), z_dim_(z_dim), trunk_(env::kCellChannels, layout.view_size, hidden) {}

std::string InfoBotForward::signature() const {
  SignatureBuilder s;
  trunk_.describe(s, "trunk");
  s.gru("gru", hidden_ + env::kNumDirections, hidden_);
  s.linear("z_hidden", hidden_ + 2, kHeadWidth);
  s.linear("mu", kHeadWidth, z_dim_);
  s.linear("std", kHeadWidth, z_dim_);
  s.linear("actor_hidden", hidden_ + z_dim_, kHeadWidth);
  s.linear("actor_out", kHeadWidth, env::kNumActions);
  s.linear("critic_hidden", hidden_ + z_dim_, kHeadWidth);
  s.linear("critic_out", kHeadWidth, 1);
  return s.str();
}

void InfoBotForward::load(const float* flat, int64_t n) {
  ParameterReader reader(flat, n, "InfoBot");
  trunk_.read(reader);
  gru_.read(reader, hidden_ + env::kNumDirections, hidden_);
  z_hidden_.read(reader, hidden_ + 2, kHeadWidth);
  mu_.read(reader, kHeadWidth, z_dim_);
  std_.read(reader, kHeadWidth, z_dim_);
  actor_hidden_.read(reader, hidden_ + z_dim_, kHeadWidth);
  actor_out_.read(reader, kHeadWidth, env::kNumActions);
  reader.skip(static_cast<int64_t>(hidden_ + z_dim_) * kHeadWidth + kHeadWidth + kHeadWidth + 1);  // the critic
  reader.finish();
}

void InfoBotForward::advance(const float* obs, int64_t n, Matrix& h) {
  input_gates(obs, n, gates_);
  advance_from_gates(gates_, h);
}

void InfoBotForward::input_gates(const float* obs, int64_t n, Matrix& gi) {
  const ConstMatrixMap x(obs, n, layout_.size);
  trunk_.forward(obs + layout_.image_offset, n, layout_.size, trunk_out_);
  gru_in_.resize(n, hidden_ + env::kNumDirections);
  gru_in_ << trunk_out_, x.middleCols(layout_.direction_offset, env::kNumDirections);
  gru_.input_gates(gru_in_, gi);
}

void InfoBotForward::code(const float* obs, int64_t n, const Matrix& h, Matrix& mu, Matrix& sigma) {
  z_in_.resize(n, hidden_ + 2);
  z_in_ << h, ConstMatrixMap(obs, n, layout_.size).middleCols(layout_.goal_offset, 2);
  z_hidden_.forward(z_in_, u_);
  u_ = u_.array().tanh();
  mu_.forward(u_, mu);
  std_.forward(u_, sigma);
  softplus_std(sigma);
}

void InfoBotForward::step(const float* obs, int64_t n, Matrix& h, const float* noise, Matrix& log_probs) {
  advance(obs, n, h);
  code(obs, n, h, mu_out_, std_out_);
  actor_in_.resize(n, hidden_ + z_dim_);
  actor_in_.leftCols(hidden_) = h;
  actor_in_.rightCols(z_dim_) = mu_out_.array() + std_out_.array() * ConstMatrixMap(noise, n, z_dim_).array();
  actor_hidden_.forward(actor_in_, actor_hidden_out_);
  actor_hidden_out_ = actor_hidden_out_.array().tanh();
  actor_out_.forward(actor_hidden_out_, log_probs);
  log_softmax_rows(log_probs);
}

}  // namespace irvic::inference
