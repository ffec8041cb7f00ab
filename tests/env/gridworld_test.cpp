#include <gtest/gtest.h>

#include "common/env/gridworld.h"
#include "tests/env/test_worlds.h"

using namespace irvic::env;
using irvic::env::testing::walled_room;
using irvic::env::testing::world_of;

TEST(GridWorldTest, TurningRotatesInPlaceAndCountsAStep) {
  GridWorld w = world_of(walled_room(5, 5, {2, 2}, 0));
  w.step(Action::Left);
  EXPECT_EQ(w.agent_dir(), 3);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 2}));
  EXPECT_EQ(w.step_count(), 1);
  w.set_agent({2, 2}, 3);
  w.step(Action::Right);
  EXPECT_EQ(w.agent_dir(), 0);
  EXPECT_EQ(w.step_count(), 2);
}

TEST(GridWorldTest, ForwardIntoWallOrClosedDoorDoesNotMoveButCounts) {
  Layout l = walled_room(5, 5, {1, 2}, 2);  // facing the west wall
  l.grid.set({2, 1}, door_cell(Colour::Red, DoorState::Closed));
  GridWorld w = world_of(l);
  StepOutcome o = w.step(Action::Forward);
  EXPECT_EQ(w.agent_pos(), (Vec2{1, 2}));
  EXPECT_EQ(o.reward, 0.0);
  EXPECT_FALSE(o.terminated);
  EXPECT_EQ(w.step_count(), 1);
  w.set_agent({2, 2}, 3);  // facing the closed door at (2, 1)
  o = w.step(Action::Forward);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 2}));
  EXPECT_EQ(w.step_count(), 2);
}

TEST(GridWorldTest, ForwardMovesOntoOpenDoorAndEmptyCells) {
  Layout l = walled_room(5, 5, {2, 3}, 3);
  l.grid.set({2, 2}, door_cell(Colour::Red, DoorState::Open));
  GridWorld w = world_of(l);
  w.step(Action::Forward);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 2}));
  w.step(Action::Forward);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 1}));
}

TEST(GridWorldTest, ForwardIntoGoalMovesTerminatesAndPaysTheDecayingReward) {
  Layout l = walled_room(5, 5, {1, 1}, 0);
  l.grid.set({2, 1}, kGoalCell);
  l.goal_pos = {2, 1};
  GridWorld w = world_of(l, 40);
  const StepOutcome o = w.step(Action::Forward);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 1}));
  EXPECT_TRUE(o.terminated);
  EXPECT_FALSE(o.truncated);
  EXPECT_EQ(o.reward, 0.9775);
}

TEST(GridWorldTest, SuccessRewardIsBitExactForTheSpecExamples) {
  EXPECT_EQ(success_reward(1, 40), 0.9775);
  EXPECT_EQ(success_reward(8, 40), 0.82);
  EXPECT_EQ(success_reward(13, 60), 0.8049999999999999);
  EXPECT_EQ(success_reward(37, 100), 0.667);
  EXPECT_EQ(success_reward(50, 120), 0.625);
  EXPECT_EQ(success_reward(40, 40), 0.09999999999999998);
}

TEST(GridWorldTest, ToggleFlipsTheDoorInFrontBothWays) {
  Layout l = walled_room(5, 5, {2, 3}, 3);
  l.grid.set({2, 2}, door_cell(Colour::Blue, DoorState::Closed));
  GridWorld w = world_of(l);
  w.step(Action::Toggle);
  EXPECT_EQ(w.grid().at({2, 2}), door_cell(Colour::Blue, DoorState::Open));
  w.step(Action::Toggle);
  EXPECT_EQ(w.grid().at({2, 2}), door_cell(Colour::Blue, DoorState::Closed));
  EXPECT_EQ(w.step_count(), 2);
}

TEST(GridWorldTest, ToggleFromADoorwayReachesTheNextCellOnly) {
  Layout l = walled_room(6, 5, {2, 2}, 0);
  l.grid.set({2, 2}, door_cell(Colour::Green, DoorState::Open));  // the agent stands on it
  l.grid.set({3, 2}, door_cell(Colour::Red, DoorState::Closed));
  GridWorld w = world_of(l);
  w.step(Action::Toggle);
  EXPECT_EQ(w.grid().at({2, 2}).state, DoorState::Open);
  EXPECT_EQ(w.grid().at({3, 2}).state, DoorState::Open);
}

TEST(GridWorldTest, ToggleOnWallEmptyGoalOrLockedDoorChangesNothing) {
  Layout l = walled_room(5, 5, {1, 1}, 3);
  l.grid.set({2, 2}, kGoalCell);
  l.grid.set({3, 1}, door_cell(Colour::Purple, DoorState::Locked));
  GridWorld w = world_of(l);
  const Grid before = w.grid();
  w.step(Action::Toggle);  // wall
  w.set_agent({1, 2}, 0);
  w.step(Action::Toggle);  // goal
  w.set_agent({1, 2}, 1);
  w.step(Action::Toggle);  // empty
  w.set_agent({2, 1}, 0);
  w.step(Action::Toggle);  // locked door, no key
  EXPECT_EQ(w.grid(), before);
  EXPECT_EQ(w.step_count(), 4);
}

TEST(GridWorldTest, PickupDropAndDoneAreNoOpsThatCount) {
  GridWorld w = world_of(walled_room(5, 5, {2, 2}, 1));
  const Grid before = w.grid();
  for (Action a : {Action::Pickup, Action::Drop, Action::Done}) {
    const StepOutcome o = w.step(a);
    EXPECT_EQ(o.reward, 0.0);
    EXPECT_FALSE(o.terminated);
  }
  EXPECT_EQ(w.grid(), before);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 2}));
  EXPECT_EQ(w.agent_dir(), 1);
  EXPECT_EQ(w.step_count(), 3);
}

TEST(GridWorldTest, TruncationFlagRisesExactlyAtMaxSteps) {
  GridWorld w = world_of(walled_room(5, 5, {2, 2}, 0), 5);
  for (int i = 1; i < 5; ++i) EXPECT_FALSE(w.step(Action::Left).truncated) << i;
  EXPECT_TRUE(w.step(Action::Left).truncated);
}

TEST(GridWorldTest, GoalOnTheLastStepSetsBothFlagsAndStillPays) {
  Layout l = walled_room(5, 5, {1, 1}, 0);
  l.grid.set({2, 1}, kGoalCell);
  l.goal_pos = {2, 1};
  GridWorld w = world_of(l, 40);
  for (int i = 0; i < 39; ++i) w.step(Action::Done);
  const StepOutcome o = w.step(Action::Forward);
  EXPECT_TRUE(o.terminated);
  EXPECT_TRUE(o.truncated);
  EXPECT_EQ(o.reward, 0.09999999999999998);
}

TEST(GridWorldTest, SteppingAfterTheEndKeepsCountingAndReEnteringTheGoalPaysAgain) {
  Layout l = walled_room(5, 5, {1, 1}, 0);
  l.grid.set({2, 1}, kGoalCell);
  l.goal_pos = {2, 1};
  GridWorld w = world_of(l, 4);
  EXPECT_TRUE(w.step(Action::Forward).terminated);
  w.step(Action::Left);
  w.step(Action::Left);                                    // facing west, back to (1, 1)
  EXPECT_FALSE(w.step(Action::Forward).terminated);        // onto (1, 1)
  w.step(Action::Right);
  w.step(Action::Right);
  const StepOutcome o = w.step(Action::Forward);           // step 7 re-enters the goal
  EXPECT_TRUE(o.terminated);
  EXPECT_TRUE(o.truncated);
  EXPECT_EQ(o.reward, success_reward(7, 4));
  EXPECT_LT(o.reward, 0.0);
  EXPECT_EQ(w.step_count(), 7);
}

TEST(GridWorldTest, ForwardFromTheGoalIntoAWallStaysWithoutReward) {
  Layout l = walled_room(4, 4, {2, 1}, 0);
  l.grid.set({2, 1}, kGoalCell);
  l.goal_pos = {2, 1};
  GridWorld w = world_of(l);
  const StepOutcome o = w.step(Action::Forward);
  EXPECT_EQ(w.agent_pos(), (Vec2{2, 1}));
  EXPECT_FALSE(o.terminated);
  EXPECT_EQ(o.reward, 0.0);
}

TEST(GridWorldTest, InvalidActionIsRejectedWithoutCounting) {
  GridWorld w = world_of(walled_room(5, 5, {2, 2}, 0));
  EXPECT_THROW(w.step(static_cast<Action>(7)), std::invalid_argument);
  EXPECT_THROW(w.step(static_cast<Action>(-1)), std::invalid_argument);
  EXPECT_EQ(w.step_count(), 0);
}

TEST(GridWorldTest, LoadRejectsAnAgentStartOnAWall) {
  GridWorld w;
  EXPECT_THROW(w.load(walled_room(5, 5, {0, 0}, 0), 10), std::invalid_argument);
  EXPECT_THROW(w.load(walled_room(5, 5, {2, 2}, 0), 0), std::invalid_argument);
}
