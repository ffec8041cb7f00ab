#include "common/env/placement.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace irvic::env {
namespace {

struct Rect {
  int x0, y0, x1, y1;  // [x0, x1) x [y0, y1)
};

Rect clip(const Grid& grid, Vec2 top, Vec2 size) {
  const int x0 = std::max(top.x, 0);
  const int y0 = std::max(top.y, 0);
  return {x0, y0, std::min(x0 + size.x, grid.width()), std::min(y0 + size.y, grid.height())};
}

}  // namespace

Vec2 sample_free_cell(const Grid& grid, Vec2 top, Vec2 size, Vec2 agent_pos, RandomSource& rng) {
  const Rect r = clip(grid, top, size);
  for (;;) {
    Vec2 p;
    p.x = rng.uniform_int(r.x0, r.x1, DrawSite::Position);
    p.y = rng.uniform_int(r.y0, r.y1, DrawSite::Position);
    if (grid.at(p).type != ObjectType::Empty) continue;
    if (p == agent_pos) continue;
    return p;
  }
}

void require_free_cell(const Grid& grid, Vec2 top, Vec2 size, Vec2 agent_pos, const char* what) {
  const Rect r = clip(grid, top, size);
  for (int y = r.y0; y < r.y1; ++y) {
    for (int x = r.x0; x < r.x1; ++x) {
      if (grid.at({x, y}).type == ObjectType::Empty && Vec2{x, y} != agent_pos) return;
    }
  }
  throw std::runtime_error(std::string("no free cell to place the ") + what + " in the rectangle at (" +
                           std::to_string(top.x) + ", " + std::to_string(top.y) + ") of size " +
                           std::to_string(size.x) + "x" + std::to_string(size.y));
}

Vec2 place_object(Layout& layout, Cell object, Vec2 top, Vec2 size, RandomSource& rng) {
  const Vec2 p = sample_free_cell(layout.grid, top, size, layout.agent_pos, rng);
  layout.grid.set(p, object);
  return p;
}

void place_agent(Layout& layout, Vec2 top, Vec2 size, RandomSource& rng) {
  layout.agent_pos = sample_free_cell(layout.grid, top, size, kNoPosition, rng);
  layout.agent_dir = rng.uniform_int(0, kNumDirections, DrawSite::Direction);
}

}  // namespace irvic::env
