#pragma once
// MiniGrid's rejection samplers `place_obj` and `place_agent`.
#include "common/env/layout.h"
#include "common/env/random.h"

namespace irvic::env {

// Draws x then y uniformly in [top, top + size) clipped to the grid until the
// cell is empty and is not `agent_pos`; retries forever, as MiniGrid does.
Vec2 sample_free_cell(const Grid& grid, Vec2 top, Vec2 size, Vec2 agent_pos, RandomSource& rng);

// Puts `object` on a free cell of the rectangle and returns its position.
Vec2 place_object(Layout& layout, Cell object, Vec2 top, Vec2 size, RandomSource& rng);

// Moves the agent to a free cell of the rectangle and draws its direction.
void place_agent(Layout& layout, Vec2 top, Vec2 size, RandomSource& rng);

// Throws unless some cell of the rectangle (clipped to the grid) is free, so
// that the samplers above cannot spin forever on a full rectangle.
void require_free_cell(const Grid& grid, Vec2 top, Vec2 size, Vec2 agent_pos, const char* what);

}  // namespace irvic::env
