#include "common/env/render.h"

namespace irvic::env {
namespace {

char cell_char(Cell c) {
  switch (c.type) {
    case ObjectType::Wall: return '#';
    case ObjectType::Goal: return 'G';
    case ObjectType::Door:
      return c.state == DoorState::Open ? '_' : c.state == DoorState::Closed ? 'D' : 'L';
    case ObjectType::Empty: return '.';
    case ObjectType::Lava: return '~';
    default: return '?';
  }
}

}  // namespace

std::string render_ascii(const Grid& grid, Vec2 agent_pos, int agent_dir) {
  static const char kAgent[kNumDirections] = {'>', 'v', '<', '^'};
  std::string out;
  out.reserve(static_cast<size_t>(grid.width() + 1) * grid.height());
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      out += Vec2{x, y} == agent_pos ? kAgent[agent_dir] : cell_char(grid.at({x, y}));
    }
    if (y + 1 < grid.height()) out += '\n';
  }
  return out;
}

std::string render_ascii(const GridWorld& world) {
  return render_ascii(world.grid(), world.agent_pos(), world.agent_dir());
}

}  // namespace irvic::env
