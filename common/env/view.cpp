#include "common/env/view.h"

#include <stdexcept>
#include <string>

namespace irvic::env {

void check_view_size(int view_size) {
  if (view_size < 3 || view_size > kMaxViewSize || view_size % 2 == 0) {
    throw std::invalid_argument("view size must be odd and in [3, " + std::to_string(kMaxViewSize) + "], got " +
                                std::to_string(view_size));
  }
}

void observe_view(const Grid& grid, Vec2 pos, int dir, int view_size, Cell* out) {
  const int V = view_size;
  const int half = V / 2;
  const Vec2 f = kForward[dir];
  const Vec2 r = kRight[dir];

  // Row-major scratch (index vy * V + vx) so the flood walks rows contiguously.
  Cell cells[kMaxViewSize * kMaxViewSize];
  bool see_through[kMaxViewSize * kMaxViewSize];
  bool visible[kMaxViewSize * kMaxViewSize];
  for (int vy = 0; vy < V; ++vy) {
    const Vec2 row_origin = pos + (V - 1 - vy) * f;
    for (int vx = 0; vx < V; ++vx) {
      const Vec2 w = row_origin + (vx - half) * r;
      const Cell c = grid.contains(w) ? grid.at(w) : kWallCell;
      const int i = vy * V + vx;
      cells[i] = c;
      see_through[i] = is_transparent(c);
      visible[i] = false;
    }
  }

  visible[(V - 1) * V + half] = true;
  for (int vy = V - 1; vy >= 0; --vy) {
    bool* row = visible + vy * V;
    bool* above = vy > 0 ? row - V : row;  // only written when vy > 0
    const bool* clear = see_through + vy * V;
    for (int vx = 0; vx < V - 1; ++vx) {
      if (!row[vx] || !clear[vx]) continue;
      row[vx + 1] = true;
      if (vy > 0) above[vx + 1] = above[vx] = true;
    }
    for (int vx = V - 1; vx > 0; --vx) {
      if (!row[vx] || !clear[vx]) continue;
      row[vx - 1] = true;
      if (vy > 0) above[vx - 1] = above[vx] = true;
    }
  }

  // The agent's cell shows what it carries: nothing, in these worlds.
  cells[(V - 1) * V + half] = kEmptyCell;
  for (int vx = 0; vx < V; ++vx) {
    for (int vy = 0; vy < V; ++vy) {
      const int i = vy * V + vx;
      out[vx * V + vy] = visible[i] ? cells[i] : kUnseenCell;
    }
  }
}

}  // namespace irvic::env
