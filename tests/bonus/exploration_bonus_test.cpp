// The count term and the heuristic cells of the exploration bonus, and what
// ExplorationBonus writes per step on a real env.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/bonus/exploration_bonus.h"
#include "common/bonus/heuristic_cells.h"
#include "common/bonus/visit_counts.h"

using namespace irvic;

TEST(EpisodeVisitCounts, EveryCellStartsAtOneAndEachVisitAddsOne) {
  bonus::EpisodeVisitCounts counts(2, 5, 4);
  EXPECT_EQ(counts.count(0, 2, 3), 1);
  EXPECT_EQ(counts.visit(0, 2, 3), 2);
  EXPECT_EQ(counts.visit(0, 2, 3), 3);
  EXPECT_EQ(counts.count(0, 1, 3), 1) << "other cells are untouched";
  EXPECT_EQ(counts.count(1, 2, 3), 1) << "envs count separately";
  counts.reset(0);
  EXPECT_EQ(counts.count(0, 2, 3), 1);
  EXPECT_THROW(counts.visit(0, 5, 0), std::out_of_range);
}

TEST(HeuristicCells, MarksDoorwaysAndRoomCornersOnly) {
  // A 6x5 room: walls around a 4x3 interior, a door in the left wall at (0, 2).
  env::Grid grid(6, 5, env::kEmptyCell);
  for (int x = 0; x < 6; ++x) {
    grid.set({x, 0}, env::kWallCell);
    grid.set({x, 4}, env::kWallCell);
  }
  for (int y = 0; y < 5; ++y) {
    grid.set({0, y}, env::kWallCell);
    grid.set({5, y}, env::kWallCell);
  }
  grid.set({0, 2}, env::Cell{env::ObjectType::Door, env::Colour::Red, env::DoorState::Closed});
  std::vector<uint8_t> mask(30);
  bonus::mark_doorways_and_corners(grid, mask.data());
  std::vector<env::Vec2> marked;
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 6; ++x) {
      if (mask[y * 6 + x]) marked.push_back({x, y});
    }
  }
  const std::vector<env::Vec2> expected{{1, 1}, {4, 1}, {0, 2}, {1, 3}, {4, 3}};
  EXPECT_EQ(marked, expected);
}

namespace {
env::VectorEnvOptions one_multiroom_env() {
  env::VectorEnvOptions vo;
  vo.spec = env::env_spec_from_name("MultiRoom-N2-S4-V3");
  vo.num_envs = 1;
  vo.seed = 3;
  return vo;
}
}  // namespace

TEST(ExplorationBonus, CountBonusIsKappaOverRootOfTheEpisodeCountTurningIncluded) {
  env::VectorEnv envs(one_multiroom_env());
  envs.reset_all();
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::COUNT);
  config.set_kappa(0.1f);
  bonus::ExplorationBonus bonus(config, nullptr);
  bonus.start(envs);
  const int32_t turn_left = 0;
  float b = 0.0f;
  int t = 0;
  while (!envs.done()[0] && t < 1000) {
    envs.step(&turn_left);
    bonus.after_step(envs, &b);
    ++t;
    // The spawn cell starts at 1; after t turns in place it holds 1 + t.
    EXPECT_NEAR(b, 0.1f / std::sqrt(1.0f + t), 1e-6) << "step " << t;
  }
  ASSERT_EQ(t, 40) << "turning forever ends at MultiRoom-N2's time limit, 20 * 2 steps";
  envs.step(&turn_left);
  bonus.after_step(envs, &b);
  EXPECT_NEAR(b, 0.1f / std::sqrt(2.0f), 1e-6) << "a new episode starts its counts again";
}

TEST(ExplorationBonus, HeuristicKappaAppliesAtCornersAndDoorways) {
  env::VectorEnvOptions vo;
  vo.spec = env::env_spec_from_name("MultiRoom-N2-S6-V3");
  vo.num_envs = 64;
  vo.seed = 5;
  env::VectorEnv envs(vo);
  envs.reset_all();
  proto::BonusConfig config;
  config.set_kind(proto::BonusConfig::HEURISTIC);
  config.set_kappa(0.1f);
  config.set_heuristic_kappa(0.105f);
  bonus::ExplorationBonus bonus(config, nullptr);
  bonus.start(envs);
  std::vector<uint8_t> special(64);
  for (int i = 0; i < 64; ++i) {
    special[i] = bonus::is_doorway_or_corner(envs.env(i).world().grid(), envs.env(i).world().agent_pos());
  }
  const std::vector<int32_t> turn_left(64, 0);
  std::vector<float> b(64);
  envs.step(turn_left.data());
  bonus.after_step(envs, b.data());
  int corners = 0;
  for (int i = 0; i < 64; ++i) {
    EXPECT_NEAR(b[i], (special[i] ? 0.105f : 0.1f) / std::sqrt(2.0f), 1e-6) << "env " << i;
    corners += special[i];
  }
  EXPECT_GT(corners, 0) << "some spawns are in corners";
  EXPECT_LT(corners, 64) << "and some are not";
}

namespace {
// b(x) = 1 + the direction x faces, read from its one-hot: which observation
// a bonus was scored on shows in its value.
class DirectionModel final : public bonus::StateBonusModel {
 public:
  explicit DirectionModel(const env::ObservationLayout& layout) : layout_(layout) {}
  void compute(const float* obs, int n, float* out) override {
    for (int i = 0; i < n; ++i) {
      const float* d = obs + static_cast<size_t>(i) * layout_.size + layout_.direction_offset;
      out[i] = 1.0f + static_cast<float>(std::max_element(d, d + env::kNumDirections) - d);
    }
  }

 private:
  env::ObservationLayout layout_;
};

int facing(const env::VectorEnv& envs) { return envs.env(0).world().agent_dir(); }
}  // namespace

TEST(ExplorationBonus, ScoredBeforeTheActionUsesThePreActionViewAndTheFinalOneWithCountOneAtEpisodeEnds) {
  for (const bool before_action : {false, true}) {
    env::VectorEnv envs(one_multiroom_env());
    envs.reset_all();
    proto::BonusConfig config;
    config.set_kind(proto::BonusConfig::IRVIC);
    config.set_kappa(0.1f);
    config.set_scored_on(before_action ? proto::BonusConfig::BEFORE_ACTION : proto::BonusConfig::REACHED);
    bonus::ExplorationBonus bonus(config, std::make_unique<DirectionModel>(envs.observation_layout()));
    bonus.start(envs);
    const int32_t turn_left = 0;
    float b = 0.0f;
    for (int t = 1; t <= 40; ++t) {
      const int dir_before = facing(envs);
      bonus.before_step(envs.observations(), 1);
      envs.step(&turn_left);
      const int dir_reached = (dir_before + 3) % 4;  // a left turn
      bonus.after_step(envs, &b);
      if (t < 40) {
        const int dir = before_action ? dir_before : dir_reached;
        ASSERT_NEAR(b, 0.1f * (1.0f + dir) / std::sqrt(1.0f + t), 1e-6) << "step " << t;
      } else {
        ASSERT_TRUE(envs.done()[0]) << "the time limit, 40 steps";
        // Both score the final view; before the action the count is taken as 1.
        const float c = before_action ? 1.0f : 41.0f;
        EXPECT_NEAR(b, 0.1f * (1.0f + dir_reached) / std::sqrt(c), 1e-6) << "before_action " << before_action;
      }
    }
  }
}
