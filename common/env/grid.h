#pragma once
// A W x H world of cells, stored row-major (index y*W + x).
#include <vector>

#include "common/env/cell.h"
#include "common/env/geometry.h"

namespace irvic::env {

class Grid {
 public:
  Grid() = default;
  Grid(int width, int height, Cell fill = kEmptyCell);

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(Vec2 p) const { return p.x >= 0 && p.y >= 0 && p.x < width_ && p.y < height_; }
  int index(Vec2 p) const { return p.y * width_ + p.x; }

  Cell at(Vec2 p) const { return cells_[index(p)]; }
  Cell& at(Vec2 p) { return cells_[index(p)]; }
  void set(Vec2 p, Cell c) { cells_[index(p)] = c; }

  void horizontal_wall(int x, int y, int length);
  void vertical_wall(int x, int y, int length);
  // Walls on the border of the rectangle [top, top + size).
  void rectangle_walls(Vec2 top, Vec2 size);
  // Every door becomes open (and unlocked).
  void open_all_doors();

  const std::vector<Cell>& cells() const { return cells_; }

  friend bool operator==(const Grid& a, const Grid& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.cells_ == b.cells_;
  }
  friend bool operator!=(const Grid& a, const Grid& b) { return !(a == b); }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Cell> cells_;
};

}  // namespace irvic::env
