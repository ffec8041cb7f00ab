#pragma once
// MiniGrid's egocentric partial view with its occlusion flood
// (shared/design/minigrid_spec.md section 5), for any odd view size.
#include "common/env/grid.h"

namespace irvic::env {

constexpr int kMaxViewSize = 31;

// Throws unless `view_size` is odd and in [3, kMaxViewSize].
void check_view_size(int view_size);

// Writes the V x V view of an agent at `pos` facing `dir` into `out`, x-major
// like MiniGrid's image: out[vx * V + vy]. vx runs from the agent's left to its
// right, vy from the farthest row ahead to the agent's row; the agent sits at
// (V/2, V-1) and reads as empty. Hidden cells are kUnseenCell, cells outside
// the grid are walls.
void observe_view(const Grid& grid, Vec2 pos, int dir, int view_size, Cell* out);

}  // namespace irvic::env
