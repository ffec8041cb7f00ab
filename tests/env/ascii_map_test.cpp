#include <gtest/gtest.h>

#include <queue>
#include <set>

#include "common/env/ascii_map.h"
#include "common/env/render.h"

using namespace irvic::env;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_ascii_map(text, "test.map");
  } catch (const MapError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AsciiMapTest, ParsesWallsDoorsGoalAndAgent) {
  const AsciiMap m = parse_ascii_map("; a comment\n#####\n#>.G#\n#D_L#\n#####\n", "m");
  EXPECT_EQ(m.grid.width(), 5);
  EXPECT_EQ(m.grid.height(), 4);
  EXPECT_EQ(m.agent_pos, (Vec2{1, 1}));
  EXPECT_EQ(m.agent_dir, 0);
  EXPECT_EQ(m.goal_pos, (Vec2{3, 1}));
  EXPECT_EQ(m.grid.at({3, 1}), kGoalCell);
  EXPECT_EQ(m.grid.at({1, 2}), door_cell(Colour::Yellow, DoorState::Closed));
  EXPECT_EQ(m.grid.at({2, 2}), door_cell(Colour::Yellow, DoorState::Open));
  EXPECT_EQ(m.grid.at({3, 2}), door_cell(Colour::Yellow, DoorState::Locked));
  EXPECT_EQ(m.grid.at({1, 1}), kEmptyCell);
}

TEST(AsciiMapTest, ErrorsNameTheLineAndColumn) {
  EXPECT_EQ(error_of("#####\n#.x.#\n#####\n"),
            "test.map:2:3: unknown cell 'x' (use # . G D _ L > v < ^, or a space for empty)");
  EXPECT_EQ(error_of("#####\n#..#\n#####\n"), "test.map:2:5: row has 4 cells, the first row has 5");
  EXPECT_EQ(error_of("#####\n#...G\n#####\n"), "test.map:2:5: the border must be wall '#', found 'G'");
  EXPECT_EQ(error_of("; c\n#####\n#G.G#\n#####\n"), "test.map:3:4: a second goal 'G' (only one is allowed)");
  EXPECT_EQ(error_of("#####\n#>.<#\n#####\n"), "test.map:2:4: a second agent start (only one is allowed)");
  EXPECT_EQ(error_of(""), "test.map: the map is empty");
  EXPECT_EQ(error_of("##\n##\n"), "test.map:1:1: a map needs at least 3x3 cells, got 2x2");
  EXPECT_EQ(error_of("###\n#D#\n###\n"), "test.map: the map has no empty cell to spawn the agent on");
}

TEST(AsciiMapTest, MissingFileIsAMapError) {
  EXPECT_THROW(load_ascii_map("/nonexistent/maze.txt"), MapError);
}

TEST(AsciiMapTest, WithoutAnAgentStartTheAgentSpawnsOnFreeCells) {
  const MapGenerator gen(parse_ascii_map("#####\n#...#\n#.#.#\n#####\n", "m"));
  std::set<std::pair<int, int>> seen;
  for (uint64_t s = 0; s < 200; ++s) {
    Rng rng(s);
    const Layout l = gen.generate(rng);
    ASSERT_EQ(l.grid.at(l.agent_pos), kEmptyCell);
    seen.insert({l.agent_pos.x, l.agent_pos.y});
  }
  EXPECT_EQ(seen.size(), 5u);
}

TEST(AsciiMapTest, RenderedWorldParsesBackToTheSameWorld) {
  const AsciiMap m = parse_ascii_map("######\n#v..G#\n#_#D.#\n######\n", "m");
  const std::string text = render_ascii(m.grid, m.agent_pos, m.agent_dir);
  const AsciiMap back = parse_ascii_map(text, "rendered");
  EXPECT_EQ(back.grid, m.grid);
  EXPECT_EQ(back.agent_pos, m.agent_pos);
  EXPECT_EQ(back.agent_dir, m.agent_dir);
}

TEST(AsciiMapTest, Maze15IsFifteenByFifteenAndConnected) {
  const AsciiMap m = parse_ascii_map(maze15_text(), "maze15");
  ASSERT_EQ(m.grid.width(), 15);
  ASSERT_EQ(m.grid.height(), 15);
  EXPECT_EQ(m.agent_pos, kNoPosition);
  std::vector<Vec2> free;
  for (int y = 0; y < 15; ++y) {
    for (int x = 0; x < 15; ++x) {
      if (m.grid.at({x, y}) == kEmptyCell) free.push_back({x, y});
    }
  }
  ASSERT_GT(free.size(), 50u);
  std::set<std::pair<int, int>> seen{{free[0].x, free[0].y}};
  std::queue<Vec2> q;
  q.push(free[0]);
  while (!q.empty()) {
    const Vec2 p = q.front();
    q.pop();
    for (const Vec2 d : kForward) {
      const Vec2 n = p + d;
      if (m.grid.at(n) == kEmptyCell && seen.insert({n.x, n.y}).second) q.push(n);
    }
  }
  EXPECT_EQ(seen.size(), free.size());
}
