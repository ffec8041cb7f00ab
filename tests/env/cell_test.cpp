#include <gtest/gtest.h>

#include "common/env/cell.h"

using namespace irvic::env;

TEST(CellTest, TypeColourAndStateIndicesMatchMiniGrid) {
  EXPECT_EQ(static_cast<int>(ObjectType::Unseen), 0);
  EXPECT_EQ(static_cast<int>(ObjectType::Empty), 1);
  EXPECT_EQ(static_cast<int>(ObjectType::Wall), 2);
  EXPECT_EQ(static_cast<int>(ObjectType::Floor), 3);
  EXPECT_EQ(static_cast<int>(ObjectType::Door), 4);
  EXPECT_EQ(static_cast<int>(ObjectType::Key), 5);
  EXPECT_EQ(static_cast<int>(ObjectType::Ball), 6);
  EXPECT_EQ(static_cast<int>(ObjectType::Box), 7);
  EXPECT_EQ(static_cast<int>(ObjectType::Goal), 8);
  EXPECT_EQ(static_cast<int>(ObjectType::Lava), 9);
  EXPECT_EQ(static_cast<int>(ObjectType::Agent), 10);
  EXPECT_EQ(static_cast<int>(Colour::Red), 0);
  EXPECT_EQ(static_cast<int>(Colour::Green), 1);
  EXPECT_EQ(static_cast<int>(Colour::Blue), 2);
  EXPECT_EQ(static_cast<int>(Colour::Purple), 3);
  EXPECT_EQ(static_cast<int>(Colour::Yellow), 4);
  EXPECT_EQ(static_cast<int>(Colour::Grey), 5);
  EXPECT_EQ(static_cast<int>(DoorState::Open), 0);
  EXPECT_EQ(static_cast<int>(DoorState::Closed), 1);
  EXPECT_EQ(static_cast<int>(DoorState::Locked), 2);
}

TEST(CellTest, RandomColourChoicesUseTheAlphabeticalList) {
  const Colour expected[] = {Colour::Blue, Colour::Green, Colour::Grey, Colour::Purple, Colour::Red, Colour::Yellow};
  for (int i = 0; i < kNumColours; ++i) EXPECT_EQ(kColoursAlphabetical[i], expected[i]) << i;
}

TEST(CellTest, EncodingsOfFixedObjects) {
  EXPECT_EQ(kEmptyCell, (Cell{ObjectType::Empty, Colour::Red, DoorState::Open}));
  EXPECT_EQ(kWallCell, (Cell{ObjectType::Wall, Colour::Grey, DoorState::Open}));
  EXPECT_EQ(kGoalCell, (Cell{ObjectType::Goal, Colour::Green, DoorState::Open}));
  EXPECT_EQ(kUnseenCell, (Cell{ObjectType::Unseen, Colour::Red, DoorState::Open}));
}

TEST(CellTest, OnlyWallsAndShutDoorsBlockSight) {
  EXPECT_TRUE(is_transparent(kEmptyCell));
  EXPECT_TRUE(is_transparent(kGoalCell));
  EXPECT_TRUE(is_transparent(door_cell(Colour::Blue, DoorState::Open)));
  EXPECT_FALSE(is_transparent(kWallCell));
  EXPECT_FALSE(is_transparent(door_cell(Colour::Blue, DoorState::Closed)));
  EXPECT_FALSE(is_transparent(door_cell(Colour::Blue, DoorState::Locked)));
}

TEST(CellTest, AgentStandsOnEmptyGoalAndOpenDoorsOnly) {
  EXPECT_TRUE(can_overlap(kEmptyCell));
  EXPECT_TRUE(can_overlap(kGoalCell));
  EXPECT_TRUE(can_overlap(door_cell(Colour::Red, DoorState::Open)));
  EXPECT_FALSE(can_overlap(door_cell(Colour::Red, DoorState::Closed)));
  EXPECT_FALSE(can_overlap(door_cell(Colour::Red, DoorState::Locked)));
  EXPECT_FALSE(can_overlap(kWallCell));
}
