// MiniGrid's FourRooms generator (shared/design/minigrid_spec.md section 8).
#include <stdexcept>
#include <string>

#include "common/env/generator.h"
#include "common/env/placement.h"

namespace irvic::env {

FourRoomsGenerator::FourRoomsGenerator(int size) : size_(size) {
  if (size < 7) throw std::invalid_argument("FourRooms size must be at least 7, got " + std::to_string(size));
}

Layout FourRoomsGenerator::generate(RandomSource& rng) const {
  Layout layout;
  Grid& grid = layout.grid;
  grid = Grid(size_, size_);
  grid.horizontal_wall(0, 0, size_);
  grid.horizontal_wall(0, size_ - 1, size_);
  grid.vertical_wall(0, 0, size_);
  grid.vertical_wall(size_ - 1, 0, size_);

  const int room = size_ / 2;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      const int left = i * room;
      const int top = j * room;
      const int right = left + room;
      const int bottom = top + room;
      if (i + 1 < 2) {
        grid.vertical_wall(right, top, room);
        grid.set({right, rng.uniform_int(top + 1, bottom, DrawSite::TopLevel)}, kEmptyCell);
      }
      if (j + 1 < 2) {
        grid.horizontal_wall(left, bottom, room);
        grid.set({rng.uniform_int(left + 1, right, DrawSite::TopLevel), bottom}, kEmptyCell);
      }
    }
  }

  place_agent(layout, {0, 0}, {size_, size_}, rng);
  layout.goal_pos = place_object(layout, kGoalCell, {0, 0}, {size_, size_}, rng);
  return layout;
}

}  // namespace irvic::env
