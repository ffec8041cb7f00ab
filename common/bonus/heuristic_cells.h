#pragma once
// The heuristic bonus's cells of interest: doorways and room corners (floor
// cells with a wall on one side horizontally and one vertically).
#include <cstdint>

#include "common/env/grid.h"

namespace irvic::bonus {

bool is_doorway_or_corner(const env::Grid& grid, env::Vec2 cell);

// mask[y * width + x] = 1 at doorways and corners, else 0.
void mark_doorways_and_corners(const env::Grid& grid, uint8_t* mask);

}  // namespace irvic::bonus
