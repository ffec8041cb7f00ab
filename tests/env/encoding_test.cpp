#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "common/env/encoding.h"
#include "common/env/view.h"
#include "tests/env/test_worlds.h"

using namespace irvic::env;
using irvic::env::testing::walled_room;
using irvic::env::testing::world_of;

TEST(EncodingTest, LayoutSizesFor3And7Views) {
  const ObservationLayout v3(3);
  EXPECT_EQ(kCellChannels, 20);
  EXPECT_EQ(v3.image_size, 20 * 9);
  EXPECT_EQ(v3.direction_offset, 180);
  EXPECT_EQ(v3.position_offset, 184);
  EXPECT_EQ(v3.goal_offset, 186);
  EXPECT_EQ(v3.size, 188);
  EXPECT_EQ(ObservationLayout(7).size, 20 * 49 + 8);
}

TEST(EncodingTest, EveryViewCellHasExactlyOneHotPerGroupMatchingItsCell) {
  for (int v : {3, 7}) {
    Layout l = walled_room(9, 9, {4, 5}, 3);
    l.grid.set({4, 3}, door_cell(Colour::Purple, DoorState::Closed));
    l.grid.set({5, 4}, kGoalCell);
    l.goal_pos = {5, 4};
    const GridWorld w = world_of(l);
    const ObservationEncoder enc(v);
    std::vector<float> out(enc.size(), -1.0f);
    enc.encode(w, out.data());
    std::vector<Cell> view(static_cast<size_t>(v * v));
    observe_view(w.grid(), w.agent_pos(), w.agent_dir(), v, view.data());
    const int plane = v * v;
    for (int vx = 0; vx < v; ++vx) {
      for (int vy = 0; vy < v; ++vy) {
        const Cell c = view[vx * v + vy];
        const int i = vy * v + vx;
        for (int ch = 0; ch < kCellChannels; ++ch) {
          const bool hot = ch == static_cast<int>(c.type) || ch == kNumObjectTypes + static_cast<int>(c.colour) ||
                           ch == kNumObjectTypes + kNumColours + static_cast<int>(c.state);
          EXPECT_EQ(out[ch * plane + i], hot ? 1.0f : 0.0f) << "v=" << v << " ch=" << ch << " vx=" << vx << " vy=" << vy;
        }
      }
    }
  }
}

TEST(EncodingTest, DirectionPositionAndGoalVector) {
  Layout l = walled_room(25, 25, {3, 20}, 1);
  l.grid.set({18, 5}, kGoalCell);
  l.goal_pos = {18, 5};
  const GridWorld w = world_of(l);
  const ObservationEncoder enc(3);
  std::vector<float> out(enc.size());
  enc.encode(w, out.data());
  const ObservationLayout& ly = enc.layout();
  EXPECT_EQ(out[ly.direction_offset + 0], 0.0f);
  EXPECT_EQ(out[ly.direction_offset + 1], 1.0f);
  EXPECT_EQ(std::accumulate(out.begin() + ly.direction_offset, out.begin() + ly.direction_offset + 4, 0.0f), 1.0f);
  EXPECT_EQ(out[ly.position_offset], 3.0f);
  EXPECT_EQ(out[ly.position_offset + 1], 20.0f);
  EXPECT_FLOAT_EQ(out[ly.goal_offset], 15.0f / 25.0f);
  EXPECT_FLOAT_EQ(out[ly.goal_offset + 1], -15.0f / 25.0f);
}

TEST(EncodingTest, NoGoalGivesAZeroGoalVectorAndUnseenCellsEncodeAllZeroIndices) {
  // Facing the north wall from the row below it: the view rows beyond are unseen.
  const GridWorld w = world_of(walled_room(9, 9, {4, 1}, 3));
  const ObservationEncoder enc(7);
  std::vector<float> out(enc.size(), 5.0f);
  enc.encode(w, out.data());
  EXPECT_EQ(out[enc.layout().goal_offset], 0.0f);
  EXPECT_EQ(out[enc.layout().goal_offset + 1], 0.0f);
  const int plane = 49;
  const int wall_row = 5 * 7 + 3;    // (vx 3, vy 5): world (4, 0), the wall
  const int hidden_row = 4 * 7 + 3;  // (vx 3, vy 4): outside the grid, behind the wall
  EXPECT_EQ(out[static_cast<int>(ObjectType::Wall) * plane + wall_row], 1.0f);
  EXPECT_EQ(out[(kNumObjectTypes + static_cast<int>(Colour::Grey)) * plane + wall_row], 1.0f);
  EXPECT_EQ(out[static_cast<int>(ObjectType::Unseen) * plane + hidden_row], 1.0f);
  EXPECT_EQ(out[(kNumObjectTypes + 0) * plane + hidden_row], 1.0f);
  EXPECT_EQ(out[(kNumObjectTypes + kNumColours + 0) * plane + hidden_row], 1.0f);
  EXPECT_EQ(out[static_cast<int>(ObjectType::Wall) * plane + hidden_row], 0.0f);
}
