#pragma once
// Hand-built worlds for env unit tests.
#include "common/env/gridworld.h"

namespace irvic::env::testing {

// A W x H world walled on its border, agent at `pos` facing `dir`.
inline Layout walled_room(int width, int height, Vec2 pos, int dir) {
  Layout l;
  l.grid = Grid(width, height);
  l.grid.rectangle_walls({0, 0}, {width, height});
  l.agent_pos = pos;
  l.agent_dir = dir;
  return l;
}

inline GridWorld world_of(const Layout& layout, int max_steps = 100) {
  GridWorld w;
  w.load(layout, max_steps);
  return w;
}

}  // namespace irvic::env::testing
