#include "common/env/encoding.h"

#include <cstring>

#include "common/env/view.h"

namespace irvic::env {

ObservationLayout::ObservationLayout(int v) : view_size(v) {
  check_view_size(v);
  image_size = kCellChannels * v * v;
  direction_offset = image_offset + image_size;
  position_offset = direction_offset + kNumDirections;
  goal_offset = position_offset + 2;
  size = goal_offset + 2;
}

ObservationEncoder::ObservationEncoder(int view_size) : layout_(view_size) {}

void ObservationEncoder::encode(const GridWorld& world, float* out) const {
  Cell view[kMaxViewSize * kMaxViewSize];
  observe_view(world.grid(), world.agent_pos(), world.agent_dir(), layout_.view_size, view);
  encode(view, world.agent_dir(), world.agent_pos(), world.goal_pos(), out);
}

void ObservationEncoder::encode(const Cell* view, int dir, Vec2 agent_pos, Vec2 goal_pos, float* out) const {
  const int V = layout_.view_size;
  const int plane = V * V;
  std::memset(out, 0, sizeof(float) * static_cast<size_t>(layout_.size));
  float* image = out + layout_.image_offset;
  float* colour_planes = image + kNumObjectTypes * plane;
  float* state_planes = colour_planes + kNumColours * plane;
  for (int vx = 0; vx < V; ++vx) {
    for (int vy = 0; vy < V; ++vy) {
      const Cell c = view[vx * V + vy];
      const int i = vy * V + vx;
      image[static_cast<int>(c.type) * plane + i] = 1.0f;
      colour_planes[static_cast<int>(c.colour) * plane + i] = 1.0f;
      state_planes[static_cast<int>(c.state) * plane + i] = 1.0f;
    }
  }
  out[layout_.direction_offset + dir] = 1.0f;
  out[layout_.position_offset] = static_cast<float>(agent_pos.x);
  out[layout_.position_offset + 1] = static_cast<float>(agent_pos.y);
  if (goal_pos != kNoPosition) {
    out[layout_.goal_offset] = static_cast<float>(goal_pos.x - agent_pos.x) / kGoalVectorScale;
    out[layout_.goal_offset + 1] = static_cast<float>(goal_pos.y - agent_pos.y) / kGoalVectorScale;
  }
}

}  // namespace irvic::env
