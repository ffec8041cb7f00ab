#include "common/env/grid.h"

#include <stdexcept>
#include <string>

namespace irvic::env {

Grid::Grid(int width, int height, Cell fill) : width_(width), height_(height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("grid size must be positive, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
  cells_.assign(static_cast<size_t>(width) * height, fill);
}

void Grid::horizontal_wall(int x, int y, int length) {
  for (int i = 0; i < length; ++i) set({x + i, y}, kWallCell);
}

void Grid::vertical_wall(int x, int y, int length) {
  for (int j = 0; j < length; ++j) set({x, y + j}, kWallCell);
}

void Grid::rectangle_walls(Vec2 top, Vec2 size) {
  horizontal_wall(top.x, top.y, size.x);
  horizontal_wall(top.x, top.y + size.y - 1, size.x);
  vertical_wall(top.x, top.y, size.y);
  vertical_wall(top.x + size.x - 1, top.y, size.y);
}

void Grid::open_all_doors() {
  for (Cell& c : cells_) {
    if (c.type == ObjectType::Door) c.state = DoorState::Open;
  }
}

}  // namespace irvic::env
