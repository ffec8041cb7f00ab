// The episode variants the experiments need, on top of MiniGrid's generators.
#include <gtest/gtest.h>

#include <map>

#include "common/env/env.h"

using namespace irvic::env;

TEST(EnvSpecTest, NamesParseToTheirConfigsAndBack) {
  const EnvSpec n6 = env_spec_from_name("MultiRoom-N6-S25");
  EXPECT_EQ(n6.min_rooms, 6);
  EXPECT_EQ(n6.max_rooms, 6);
  EXPECT_EQ(n6.max_room_size, 25);
  EXPECT_EQ(n6.view_size, 7);
  EXPECT_EQ(n6.name(), "MultiRoom-N6-S25");
  const EnvSpec v3 = env_spec_from_name("MultiRoom-N2-S6-V3");
  EXPECT_EQ(v3.view_size, 3);
  EXPECT_EQ(v3.name(), "MultiRoom-N2-S6-V3");
  EXPECT_EQ(env_spec_from_name("FourRooms-V3").family, Family::FourRooms);
  EXPECT_EQ(env_spec_from_name("Maze15").map, "maze15");
  EXPECT_THROW(env_spec_from_name("MultiRoom-N2"), std::invalid_argument);
  EXPECT_THROW(env_spec_from_name("MultiRoom-N2-S6-V4"), std::invalid_argument);
  EXPECT_THROW(env_spec_from_name("MultiRoom-N2-S3"), std::invalid_argument);
}

TEST(EnvSpecTest, ValidationNamesTheField) {
  EnvSpec s = env_spec_from_name("FourRooms");
  s.spawn = Spawn::FirstRoom;
  try {
    s.validate();
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env.spawn"), std::string::npos) << e.what();
  }
  s = env_spec_from_name("FourRooms");
  s.goal = false;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(EnvTest, MaxStepsFollowMiniGridUnlessGiven) {
  EXPECT_EQ(Env(env_spec_from_name("MultiRoom-N2-S6")).max_steps(), 40);
  EXPECT_EQ(Env(env_spec_from_name("MultiRoom-N3-S4")).max_steps(), 60);
  EXPECT_EQ(Env(env_spec_from_name("MultiRoom-N5-S4")).max_steps(), 100);
  EXPECT_EQ(Env(env_spec_from_name("MultiRoom-N6-S25")).max_steps(), 120);
  EXPECT_EQ(Env(env_spec_from_name("FourRooms")).max_steps(), 100);
  EnvSpec s = env_spec_from_name("FourRooms");
  s.max_steps = 30;
  EXPECT_EQ(Env(s).max_steps(), 30);
}

TEST(EnvTest, DoorsOpenVariantOpensEveryDoor) {
  EnvSpec s = env_spec_from_name("MultiRoom-N5-S4");
  s.doors_open = true;
  Env env(s);
  for (uint64_t seed = 0; seed < 50; ++seed) {
    env.reset(seed);
    int doors = 0;
    for (const Cell& c : env.world().grid().cells()) {
      if (c.type != ObjectType::Door) continue;
      ++doors;
      EXPECT_EQ(c.state, DoorState::Open);
    }
    EXPECT_EQ(doors, 4);
    // The generated layout itself is untouched.
    for (const Cell& c : env.layout().grid.cells()) {
      if (c.type == ObjectType::Door) {
        EXPECT_EQ(c.state, DoorState::Closed);
      }
    }
  }
}

TEST(EnvTest, FirstRoomSpawnIsUniformOverRoomZerosInteriorWithRandomDirections) {
  EnvSpec s = env_spec_from_name("MultiRoom-N2-S6");
  s.spawn = Spawn::FirstRoom;
  Env env(s, 5);
  env.reset(3);
  const Layout layout = env.layout();
  const Room& r = layout.rooms.front();
  const int cells = (r.size.x - 2) * (r.size.y - 2);
  std::map<std::pair<int, int>, int> counts;
  std::map<int, int> dirs;
  const int n = 4000 * cells;
  for (int i = 0; i < n; ++i) {
    env.reset(layout);
    const Vec2 p = env.world().agent_pos();
    ASSERT_GT(p.x, r.top.x);
    ASSERT_GT(p.y, r.top.y);
    ASSERT_LT(p.x, r.top.x + r.size.x - 1);
    ASSERT_LT(p.y, r.top.y + r.size.y - 1);
    ++counts[{p.x, p.y}];
    ++dirs[env.world().agent_dir()];
  }
  EXPECT_EQ(static_cast<int>(counts.size()), cells);
  for (const auto& [cell, c] : counts) EXPECT_NEAR(c, 4000, 4 * 63.3) << cell.first << "," << cell.second;
  EXPECT_EQ(dirs.size(), 4u);
}

TEST(EnvTest, AnywhereSpawnCoversEveryFreeCell) {
  EnvSpec s = env_spec_from_name("FourRooms");
  s.spawn = Spawn::Anywhere;
  Env env(s, 9);
  env.reset(1);
  const Layout layout = env.layout();
  int free_cells = 0;
  for (const Cell& c : layout.grid.cells()) free_cells += c.type == ObjectType::Empty;
  std::map<std::pair<int, int>, int> counts;
  for (int i = 0; i < 200 * free_cells; ++i) {
    env.reset(layout);
    const Vec2 p = env.world().agent_pos();
    ASSERT_EQ(env.world().grid().at(p), kEmptyCell);
    ++counts[{p.x, p.y}];
  }
  EXPECT_EQ(static_cast<int>(counts.size()), free_cells);
}

TEST(EnvTest, NoGoalVariantRunsFixedLengthEpisodesOfH) {
  EnvSpec s = env_spec_from_name("MultiRoom-N2-S6-V3");
  s.goal = false;
  s.max_steps = 30;
  s.doors_open = true;
  s.spawn = Spawn::FirstRoom;
  Env env(s, 2);
  Rng rng(4);
  for (int episode = 0; episode < 200; ++episode) {
    env.reset(11);
    EXPECT_FALSE(env.world().has_goal());
    for (const Cell& c : env.world().grid().cells()) ASSERT_NE(c.type, ObjectType::Goal);
    for (int t = 1; t <= 30; ++t) {
      const StepOutcome o = env.step(static_cast<Action>(rng.below(kNumActions)));
      ASSERT_FALSE(o.terminated);
      ASSERT_EQ(o.reward, 0.0);
      ASSERT_EQ(o.truncated, t == 30);
    }
  }
}

TEST(EnvTest, RoomIndexMapsInteriorsToTheirRoomAndDoorwaysToNone) {
  Env env(env_spec_from_name("MultiRoom-N6-S25-V3"), 0);
  env.reset(3);
  const Layout& layout = env.layout();
  ASSERT_EQ(layout.rooms.size(), 6u);
  EXPECT_EQ(room_index(layout.rooms, layout.agent_pos), 0);
  EXPECT_EQ(room_index(layout.rooms, layout.goal_pos), 5);
  for (size_t r = 0; r < layout.rooms.size(); ++r) {
    const Room& room = layout.rooms[r];
    EXPECT_EQ(room_index(layout.rooms, room.top + Vec2{1, 1}), static_cast<int>(r));
    EXPECT_EQ(room_index(layout.rooms, room.top + room.size - Vec2{2, 2}), static_cast<int>(r));
    EXPECT_EQ(room_index(layout.rooms, room.top), -1);  // a corner wall
    if (r > 0) {
      EXPECT_EQ(room_index(layout.rooms, room.entry_door), -1);
    }
  }
  EXPECT_EQ(room_index({}, layout.agent_pos), -1);
}

TEST(EnvTest, StartDirectionOverridesTheDrawnOneForEveryEpisode) {
  EnvSpec s = env_spec_from_name("MultiRoom-N3-S4-V3");
  std::map<int, int> drawn;
  Env free_env(s, 5);
  for (uint64_t seed = 0; seed < 64; ++seed) {
    free_env.reset(seed);
    ++drawn[free_env.world().agent_dir()];
  }
  EXPECT_EQ(drawn.size(), 4u) << "MiniGrid draws the start direction";
  s.start_direction = 0;
  Env east(s, 5);
  for (uint64_t seed = 0; seed < 64; ++seed) {
    east.reset(seed);
    ASSERT_EQ(east.world().agent_dir(), 0) << "layout " << seed;
    ASSERT_EQ(east.world().agent_pos(), east.layout().agent_pos) << "only the direction changes";
  }
  s.spawn = Spawn::FirstRoom;
  Env east_first_room(s, 5);
  for (uint64_t seed = 0; seed < 64; ++seed) {
    east_first_room.reset(seed);
    ASSERT_EQ(east_first_room.world().agent_dir(), 0) << "also over a spawn variant's draw";
  }
  s.start_direction = 4;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(EnvTest, RandomCutoffTruncatesStepsAtItsRateAndIsOffByDefault) {
  EnvSpec s = env_spec_from_name("MultiRoom-N2-S4-V3");
  const auto turn_left = static_cast<Action>(0);
  auto cut_rate = [&](double p) {
    s.random_cutoff_prob = p;
    Env env(s, 7);
    env.reset(uint64_t{3});
    int steps = 0, cuts = 0;
    for (int i = 0; i < 200000; ++i) {
      const StepOutcome out = env.step(turn_left);
      ++steps;
      // Turning never reaches the goal: any end before the time limit is a cut.
      if (out.truncated && env.world().step_count() < env.max_steps()) ++cuts;
      if (out.terminated || out.truncated) env.reset(uint64_t{3});
    }
    return static_cast<double>(cuts) / steps;
  };
  EXPECT_EQ(cut_rate(0.0), 0.0);
  // 200k steps at 0.01: 2000 cuts expected, standard deviation about 45.
  EXPECT_NEAR(cut_rate(0.01), 0.01 * (1.0 - 1.0 / 40.0), 0.0012);
  s.random_cutoff_prob = 1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}
