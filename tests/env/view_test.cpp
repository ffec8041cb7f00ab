#include <gtest/gtest.h>

#include <vector>

#include "common/env/random.h"
#include "common/env/view.h"
#include "tests/env/test_worlds.h"

using namespace irvic::env;
using irvic::env::testing::walled_room;

namespace {

std::vector<Cell> view_of(const Grid& grid, Vec2 pos, int dir, int v) {
  std::vector<Cell> out(static_cast<size_t>(v * v));
  observe_view(grid, pos, dir, v, out.data());
  return out;
}

Cell at(const std::vector<Cell>& view, int v, int vx, int vy) { return view[vx * v + vy]; }

// The spec's per-direction formulas (section 5.1), written out independently.
Vec2 world_cell(Vec2 p, int dir, int v, int vx, int vy) {
  const int far = v - 1, half = v / 2;
  switch (dir) {
    case 0: return {p.x + far - vy, p.y + vx - half};
    case 1: return {p.x + half - vx, p.y + far - vy};
    case 2: return {p.x - far + vy, p.y + half - vx};
    default: return {p.x + vx - half, p.y - far + vy};
  }
}

}  // namespace

// Distinct markers (ball colours x types) on every world cell land where the
// formulas say, for each direction; see-through-everything worlds avoid occlusion.
TEST(ViewTest, ViewCellsMapToTheSpecWorldCellsForEveryDirectionAndSize) {
  for (int v : {3, 5, 7}) {
    for (int dir = 0; dir < 4; ++dir) {
      Grid grid(40, 40);
      const Cell markers[] = {Cell{ObjectType::Ball, Colour::Red, DoorState::Open},
                              Cell{ObjectType::Key, Colour::Blue, DoorState::Open},
                              Cell{ObjectType::Floor, Colour::Purple, DoorState::Open}};
      for (int y = 0; y < 40; ++y) {
        for (int x = 0; x < 40; ++x) grid.set({x, y}, markers[(x * 7 + y * 13) % 3]);
      }
      const Vec2 pos{20, 20};
      grid.set(pos, kEmptyCell);
      const auto view = view_of(grid, pos, dir, v);
      for (int vx = 0; vx < v; ++vx) {
        for (int vy = 0; vy < v; ++vy) {
          if (vx == v / 2 && vy == v - 1) {
            EXPECT_EQ(at(view, v, vx, vy), kEmptyCell);
            continue;
          }
          EXPECT_EQ(at(view, v, vx, vy), grid.at(world_cell(pos, dir, v, vx, vy)))
              << "v=" << v << " dir=" << dir << " vx=" << vx << " vy=" << vy;
        }
      }
    }
  }
}

TEST(ViewTest, CellsOutsideTheGridReadAsGreyWallsWhenVisible) {
  Grid grid(5, 5);  // no border walls, so sight reaches the edge
  const auto view = view_of(grid, {2, 1}, 3, 7);  // facing north, one row from the top
  // vy = 5 is world row 0 (inside); vy = 4 is row -1 (outside): visible padding.
  EXPECT_EQ(at(view, 7, 3, 5), kEmptyCell);
  EXPECT_EQ(at(view, 7, 3, 4), kWallCell);
  // Behind the padding row nothing is visible.
  EXPECT_EQ(at(view, 7, 3, 3), kUnseenCell);
  // Columns outside the grid on the agent's row are walls too.
  EXPECT_EQ(at(view, 7, 0, 6), kWallCell);
}

// Spec section 5.4: MultiRoom-N3-S4 seed 0, episode 0, right after reset.
TEST(ViewTest, WorkedExampleFromTheSpec) {
  Grid grid(25, 25);
  grid.rectangle_walls({19, 14}, {4, 4});
  grid.rectangle_walls({18, 17}, {4, 4});
  grid.set({20, 17}, door_cell(Colour::Yellow, DoorState::Closed));
  const auto view = view_of(grid, {21, 16}, 2, 7);
  const char* expected[7] = {"???????", "???????", "???????", "???????", "??####?", "??D..#?", "??#A.#?"};
  for (int vy = 0; vy < 7; ++vy) {
    for (int vx = 0; vx < 7; ++vx) {
      const Cell c = at(view, 7, vx, vy);
      Cell want = kUnseenCell;
      switch (expected[vy][vx]) {
        case '#': want = kWallCell; break;
        case '.':
        case 'A': want = kEmptyCell; break;
        case 'D': want = door_cell(Colour::Yellow, DoorState::Closed); break;
      }
      EXPECT_EQ(c, want) << "vx=" << vx << " vy=" << vy;
    }
  }
}

TEST(ViewTest, ClosedDoorHidesTheRoomBehindAndOpeningRevealsIt) {
  Layout l = walled_room(9, 9, {4, 7}, 3);
  l.grid.horizontal_wall(0, 5, 9);
  l.grid.set({4, 5}, door_cell(Colour::Red, DoorState::Closed));
  const auto shut = view_of(l.grid, {4, 7}, 3, 7);
  EXPECT_EQ(at(shut, 7, 3, 4), door_cell(Colour::Red, DoorState::Closed));
  EXPECT_EQ(at(shut, 7, 3, 3), kUnseenCell);
  l.grid.set({4, 5}, door_cell(Colour::Red, DoorState::Open));
  const auto open = view_of(l.grid, {4, 7}, 3, 7);
  EXPECT_EQ(at(open, 7, 3, 4), door_cell(Colour::Red, DoorState::Open));
  EXPECT_EQ(at(open, 7, 3, 3), kEmptyCell);
}

TEST(ViewTest, SightSlipsDiagonallyPastASingleWallCell) {
  Grid grid(11, 11);
  grid.set({5, 7}, kWallCell);  // directly ahead of an agent at (5, 8) facing north
  const auto view = view_of(grid, {5, 8}, 3, 7);
  EXPECT_EQ(at(view, 7, 3, 5), kWallCell);
  EXPECT_EQ(at(view, 7, 3, 4), kEmptyCell);
}

TEST(ViewTest, AgentCellReadsEmptyEvenInADoorwayOrOnTheGoal) {
  Layout l = walled_room(7, 7, {3, 3}, 0);
  l.grid.set({3, 3}, door_cell(Colour::Blue, DoorState::Open));
  for (int v : {3, 7}) EXPECT_EQ(at(view_of(l.grid, {3, 3}, 0, v), v, v / 2, v - 1), kEmptyCell);
  l.grid.set({3, 3}, kGoalCell);
  for (int v : {3, 7}) EXPECT_EQ(at(view_of(l.grid, {3, 3}, 0, v), v, v / 2, v - 1), kEmptyCell);
}

// The spec's second formulation: per row, sideways spread through transparent
// cells (including the first opaque one), then each visible transparent cell
// lights the three cells above it.
TEST(ViewTest, TwoSweepFloodEqualsTheClosureFormulationOnRandomViews) {
  Rng rng(42);
  for (int trial = 0; trial < 20000; ++trial) {
    const int v = trial % 2 ? 7 : 3;
    Grid grid(v, v);
    for (int y = 0; y < v; ++y) {
      for (int x = 0; x < v; ++x) {
        const uint32_t r = rng.below(10);
        grid.set({x, y}, r < 3 ? kWallCell : r < 4 ? door_cell(Colour::Red, DoorState::Closed) : kEmptyCell);
      }
    }
    // Agent at the bottom middle facing north: view cell (vx, vy) is world (vx, vy).
    const Vec2 pos{v / 2, v - 1};
    grid.set(pos, kEmptyCell);
    const auto view = view_of(grid, pos, 3, v);

    std::vector<char> vis(static_cast<size_t>(v * v), 0);
    auto clear = [&](int x, int y) { return is_transparent(grid.at({x, y})); };
    vis[(v - 1) * v + v / 2] = 1;
    for (int y = v - 1; y >= 0; --y) {
      for (int x = 0; x < v; ++x) {
        if (!vis[y * v + x] || !clear(x, y)) continue;
        for (int nx = x + 1; nx < v; ++nx) {
          vis[y * v + nx] = 1;
          if (!clear(nx, y)) break;
        }
        for (int nx = x - 1; nx >= 0; --nx) {
          vis[y * v + nx] = 1;
          if (!clear(nx, y)) break;
        }
      }
      if (y == 0) break;
      for (int x = 0; x < v; ++x) {
        if (!vis[y * v + x] || !clear(x, y)) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          if (x + dx >= 0 && x + dx < v) vis[(y - 1) * v + x + dx] = 1;
        }
      }
    }
    for (int y = 0; y < v; ++y) {
      for (int x = 0; x < v; ++x) {
        const bool seen = at(view, v, x, y) != kUnseenCell;
        ASSERT_EQ(seen, vis[y * v + x] != 0) << "trial " << trial << " cell " << x << "," << y;
      }
    }
  }
}

TEST(ViewTest, RejectsEvenOrTooSmallViewSizes) {
  EXPECT_THROW(check_view_size(4), std::invalid_argument);
  EXPECT_THROW(check_view_size(1), std::invalid_argument);
  EXPECT_THROW(check_view_size(kMaxViewSize + 2), std::invalid_argument);
  EXPECT_NO_THROW(check_view_size(3));
  EXPECT_NO_THROW(check_view_size(7));
}
