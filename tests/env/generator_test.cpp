// Generator properties over 10,000 seeds per named config, plus determinism.
#include <gtest/gtest.h>

#include <queue>
#include <set>
#include <vector>

#include "common/env/env.h"
#include "common/env/env_spec.h"
#include "common/env/render.h"

using namespace irvic::env;

namespace {

bool inside_interior(Vec2 p, const Room& r) {
  return p.x > r.top.x && p.y > r.top.y && p.x < r.top.x + r.size.x - 1 && p.y < r.top.y + r.size.y - 1;
}

// Breadth-first search through cells that are empty, goal or door (any state).
bool reachable(const Grid& grid, Vec2 from, Vec2 to) {
  std::vector<char> seen(grid.cells().size(), 0);
  std::queue<Vec2> q;
  q.push(from);
  seen[grid.index(from)] = 1;
  while (!q.empty()) {
    const Vec2 p = q.front();
    q.pop();
    if (p == to) return true;
    for (const Vec2 d : kForward) {
      const Vec2 n = p + d;
      if (!grid.contains(n) || seen[grid.index(n)]) continue;
      const ObjectType t = grid.at(n).type;
      if (t == ObjectType::Wall) continue;
      seen[grid.index(n)] = 1;
      q.push(n);
    }
  }
  return false;
}

struct MultiRoomCase {
  const char* name;
  int rooms;
  int max_side;
  int max_steps;
};

void PrintTo(const MultiRoomCase& c, std::ostream* os) { *os << c.name; }

class MultiRoomProperties : public ::testing::TestWithParam<MultiRoomCase> {};

}  // namespace

TEST_P(MultiRoomProperties, HoldOnTenThousandSeeds) {
  const MultiRoomCase c = GetParam();
  const EnvSpec spec = env_spec_from_name(c.name);
  const auto gen = make_generator(spec);
  EXPECT_EQ(gen->default_max_steps(), c.max_steps);
  std::set<Colour> colours_seen;
  int rooms_touching_right_column = 0;
  for (uint64_t seed = 0; seed < 10000; ++seed) {
    Rng rng(seed);
    const Layout l = gen->generate(rng);
    const std::string where = std::string(c.name) + " seed " + std::to_string(seed) + "\n" +
                              render_ascii(l.grid, l.agent_pos, l.agent_dir);
    ASSERT_EQ(static_cast<int>(l.rooms.size()), c.rooms) << where;
    int doors = 0;
    for (const Cell& cell : l.grid.cells()) {
      if (cell.type != ObjectType::Door) continue;
      ++doors;
      ASSERT_EQ(cell.state, DoorState::Closed) << where;
    }
    ASSERT_EQ(doors, c.rooms - 1) << where;
    Colour previous = Colour::Red;
    for (int i = 0; i < c.rooms; ++i) {
      const Room& r = l.rooms[i];
      ASSERT_GE(r.size.x, 4) << where;
      ASSERT_GE(r.size.y, 4) << where;
      ASSERT_LE(r.size.x, c.max_side) << where;
      ASSERT_LE(r.size.y, std::min(c.max_side, 24)) << where;
      ASSERT_LT(r.top.y + r.size.y, 25) << "a room touches the bottom row: " << where;
      rooms_touching_right_column += r.top.x + r.size.x == 25;
      if (i == 0) {
        ASSERT_EQ(r.entry_door, r.top) << where;
        if (r.exit_door) {
          ASSERT_NE(r.exit_door->x, r.top.x) << "room 0 exits west: " << where;
        }
        continue;
      }
      const Cell door = l.grid.at(r.entry_door);
      ASSERT_EQ(door.type, ObjectType::Door) << where;
      ASSERT_EQ(l.rooms[i - 1].exit_door.value_or(kNoPosition), r.entry_door) << where;
      if (i > 1) {
        ASSERT_NE(door.colour, previous) << "consecutive doors share a colour: " << where;
      }
      previous = door.colour;
      colours_seen.insert(door.colour);
    }
    ASSERT_FALSE(l.rooms.back().exit_door.has_value()) << where;
    ASSERT_TRUE(inside_interior(l.agent_pos, l.rooms.front())) << where;
    ASSERT_TRUE(inside_interior(l.goal_pos, l.rooms.back())) << where;
    ASSERT_EQ(l.grid.at(l.goal_pos), kGoalCell) << where;
    ASSERT_NE(l.agent_pos, l.goal_pos) << where;
    ASSERT_TRUE(reachable(l.grid, l.agent_pos, l.goal_pos)) << where;
  }
  EXPECT_EQ(colours_seen.size(), 6u) << "every colour should occur across layouts";
  if (c.max_side >= 10) {
    EXPECT_GT(rooms_touching_right_column, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(NamedConfigs, MultiRoomProperties,
                         ::testing::Values(MultiRoomCase{"MultiRoom-N2-S6", 2, 6, 40},
                                           MultiRoomCase{"MultiRoom-N3-S4", 3, 4, 60},
                                           MultiRoomCase{"MultiRoom-N5-S4", 5, 4, 100},
                                           MultiRoomCase{"MultiRoom-N2-S10", 2, 10, 40},
                                           MultiRoomCase{"MultiRoom-N6-S25", 6, 25, 120}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n) {
                             if (ch == '-') ch = '_';
                           }
                           return n;
                         });

TEST(FourRoomsTest, WallsGapsAgentAndGoalOnTenThousandSeeds) {
  const FourRoomsGenerator gen;
  EXPECT_EQ(gen.default_max_steps(), 100);
  for (uint64_t seed = 0; seed < 10000; ++seed) {
    Rng rng(seed);
    const Layout l = gen.generate(rng);
    const Grid& g = l.grid;
    ASSERT_EQ(g.width(), 19);
    for (int i = 0; i < 19; ++i) {
      ASSERT_EQ(g.at({i, 0}), kWallCell);
      ASSERT_EQ(g.at({i, 18}), kWallCell);
      ASSERT_EQ(g.at({0, i}), kWallCell);
      ASSERT_EQ(g.at({18, i}), kWallCell);
    }
    ASSERT_EQ(g.at({9, 9}), kWallCell);
    std::vector<Vec2> gaps;
    for (int i = 1; i < 18; ++i) {
      if (i == 9) continue;
      if (g.at({9, i}).type != ObjectType::Wall) gaps.push_back({9, i});
      if (g.at({i, 9}).type != ObjectType::Wall) gaps.push_back({i, 9});
    }
    ASSERT_EQ(gaps.size(), 4u) << seed;
    int north = 0, south = 0, west = 0, east = 0;
    for (const Vec2 p : gaps) {
      if (p.x == 9) {
        (p.y < 9 ? north : south)++;
      } else {
        (p.x < 9 ? west : east)++;
      }
    }
    ASSERT_TRUE(north == 1 && south == 1 && west == 1 && east == 1) << seed;
    ASSERT_NE(l.agent_pos, l.goal_pos);
    ASSERT_EQ(g.at(l.agent_pos), kEmptyCell);
    ASSERT_EQ(g.at(l.goal_pos), kGoalCell);
  }
}

TEST(GeneratorTest, SameSeedGivesTheSameLayoutAndResetWithoutSeedContinuesTheStream) {
  Env env(env_spec_from_name("MultiRoom-N3-S4"));
  env.reset(17);
  const Grid first = env.world().grid();
  const Vec2 start = env.world().agent_pos();
  env.reset();
  const Grid second = env.world().grid();
  EXPECT_NE(first, second);
  env.reset(17);
  EXPECT_EQ(env.world().grid(), first);
  EXPECT_EQ(env.world().agent_pos(), start);
}

TEST(GeneratorTest, MultiRoomRejectsBadParameters) {
  EXPECT_THROW(MultiRoomGenerator(0, 2, 6), std::invalid_argument);
  EXPECT_THROW(MultiRoomGenerator(3, 2, 6), std::invalid_argument);
  EXPECT_THROW(MultiRoomGenerator(2, 2, 3), std::invalid_argument);
}
