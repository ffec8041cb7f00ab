#pragma once
// The InfoBot transfer bonus: KL(p(z | h_t, goal) || N(0, I)) of a frozen
// InfoBot, whose recurrent state h_t runs over each env's episode. In Eigen, on
// the actors' InfoBot forward (torch-free; the LibTorch module's values within
// 1e-5, pinned by infobot_bonus_test). The GRU's input gates are a function
// of the view and the direction alone, so they are kept per distinct value:
// the trunk and the input's product run on new views only.
#include <vector>

#include "common/bonus/memoized_bonus.h"
#include "common/bonus/state_bonus.h"
#include "common/methods/infobot/infobot_forward.h"

namespace irvic::bonus {

class InfoBotBonus final : public StateBonusModel {
 public:
  InfoBotBonus(const FrozenModel& frozen, const env::ObservationLayout& layout);
  void compute(const float* obs, int n, float* out) override;
  void score_final(const float* obs, const int* env_index, int k, float* out) override;
  void start_episodes(const float* obs, const uint8_t* starting, int n) override;
  void reset_episodes(const uint8_t* starting, int n) override;
  BonusCacheCounts cache_counts() const override { return {lookups_, hits_}; }

 private:
  void ensure_envs(int n);  // a zero state for each of n envs, once
  // KL of the code of h [k, hidden] and obs [k][layout size] into out [k].
  void score(const float* obs, int k, const inference::Matrix& h, float* out);
  // h [k, hidden] advanced by obs [k][layout size], the input gates from the cache where it has them.
  void advance(const float* obs, int k, inference::Matrix& h);

  env::ObservationLayout layout_;
  inference::InfoBotForward forward_;
  inference::Matrix state_;  // [n, hidden]
  inference::Matrix rows_state_, mu_, sigma_;
  std::vector<int> rows_;  // the envs starting an episode
  std::vector<float> rows_obs_;
  ObservationValueCache gates_cache_;  // view and direction -> the GRU's input gates
  inference::Matrix gates_, miss_gates_;
  std::vector<int> misses_;
  std::vector<float> miss_obs_;
  int64_t lookups_ = 0, hits_ = 0;
};

}  // namespace irvic::bonus
