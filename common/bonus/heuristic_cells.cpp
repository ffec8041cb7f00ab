#include "common/bonus/heuristic_cells.h"

namespace irvic::bonus {
namespace {

bool wall(const env::Grid& grid, env::Vec2 p) {
  return !grid.contains(p) || grid.at(p).type == env::ObjectType::Wall;
}

}  // namespace

bool is_doorway_or_corner(const env::Grid& grid, env::Vec2 cell) {
  const env::ObjectType type = grid.at(cell).type;
  if (type == env::ObjectType::Door) return true;
  if (type == env::ObjectType::Wall) return false;
  const bool horizontal = wall(grid, {cell.x - 1, cell.y}) || wall(grid, {cell.x + 1, cell.y});
  const bool vertical = wall(grid, {cell.x, cell.y - 1}) || wall(grid, {cell.x, cell.y + 1});
  return horizontal && vertical;
}

void mark_doorways_and_corners(const env::Grid& grid, uint8_t* mask) {
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) mask[y * grid.width() + x] = is_doorway_or_corner(grid, {x, y}) ? 1 : 0;
  }
}

}  // namespace irvic::bonus
