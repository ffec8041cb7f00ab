#include "common/sampling/rollout_recorder.h"

#include <cstring>

namespace irvic::sampling {

namespace field = rollout::field;

RolloutRecorder::RolloutRecorder(const env::VectorEnv& envs, rollout::Rollout& rollout)
    : envs_(envs),
      rollout_(rollout),
      num_envs_(envs.num_envs()),
      view_cells_(envs.spec().view_size * envs.spec().view_size),
      views_(rollout.field(field::kViews).as<uint8_t>()),
      directions_(rollout.field(field::kDirections).as<uint8_t>()),
      positions_(rollout.field(field::kPositions).as<int16_t>()),
      goals_(rollout.field(field::kGoals).as<int16_t>()),
      end_positions_(rollout.field(field::kEndPositions).as<int16_t>()),
      actions_(rollout.field(field::kActions).as<uint8_t>()),
      rewards_(rollout.field(field::kRewards).as<float>()),
      dones_(rollout.field(field::kDones).as<uint8_t>()) {}

void RolloutRecorder::record_observation(int t) {
  const size_t row = static_cast<size_t>(t) * num_envs_;
  std::memcpy(views_ + row * view_cells_ * 3, envs_.views(), sizeof(env::Cell) * view_cells_ * num_envs_);
  for (int i = 0; i < num_envs_; ++i) {
    directions_[row + i] = static_cast<uint8_t>(envs_.env(i).world().agent_dir());
    positions_[2 * (row + i)] = static_cast<int16_t>(envs_.positions()[2 * i]);
    positions_[2 * (row + i) + 1] = static_cast<int16_t>(envs_.positions()[2 * i + 1]);
    goals_[2 * (row + i)] = static_cast<int16_t>(envs_.goals()[2 * i]);
    goals_[2 * (row + i) + 1] = static_cast<int16_t>(envs_.goals()[2 * i + 1]);
  }
}

void RolloutRecorder::record_step(int t, const int32_t* actions) {
  const size_t row = static_cast<size_t>(t) * num_envs_;
  for (int i = 0; i < num_envs_; ++i) {
    actions_[row + i] = static_cast<uint8_t>(actions[i]);
    end_positions_[2 * (row + i)] = static_cast<int16_t>(envs_.step_end_positions()[2 * i]);
    end_positions_[2 * (row + i) + 1] = static_cast<int16_t>(envs_.step_end_positions()[2 * i + 1]);
    rewards_[row + i] = envs_.rewards()[i];
    dones_[row + i] = envs_.done()[i];
    if (envs_.done()[i]) {
      rollout_.episodes.push_back(rollout::EpisodeRecord{envs_.episode_returns()[i], envs_.episode_lengths()[i],
                                                         envs_.terminated()[i] && envs_.rewards()[i] > 0.0f});
    }
  }
}

}  // namespace irvic::sampling
