#include "common/env/gridworld.h"

#include <stdexcept>
#include <string>

namespace irvic::env {

void GridWorld::load(const Layout& layout, int max_steps) {
  if (max_steps < 1) throw std::invalid_argument("max_steps must be positive, got " + std::to_string(max_steps));
  if (!layout.grid.contains(layout.agent_pos) || !can_overlap(layout.grid.at(layout.agent_pos))) {
    throw std::invalid_argument("the layout's agent start (" + std::to_string(layout.agent_pos.x) + ", " +
                                std::to_string(layout.agent_pos.y) + ") is not a cell the agent can stand on");
  }
  grid_ = layout.grid;
  agent_pos_ = layout.agent_pos;
  agent_dir_ = layout.agent_dir;
  goal_pos_ = layout.goal_pos;
  step_count_ = 0;
  max_steps_ = max_steps;
}

StepOutcome GridWorld::step(Action action) {
  if (static_cast<unsigned>(action) >= static_cast<unsigned>(kNumActions)) {
    throw std::invalid_argument("invalid action " + std::to_string(static_cast<int>(action)) + " (valid: 0..6)");
  }
  ++step_count_;
  StepOutcome out;
  const Vec2 front = front_pos();
  // MiniGrid's grids are walled on the border, so the front cell is inside
  // whenever the agent is; guard anyway for user-built worlds.
  const bool front_inside = grid_.contains(front);
  switch (action) {
    case Action::Left:
      agent_dir_ = turn_left(agent_dir_);
      break;
    case Action::Right:
      agent_dir_ = turn_right(agent_dir_);
      break;
    case Action::Forward:
      if (front_inside) {
        const Cell c = grid_.at(front);
        if (can_overlap(c)) agent_pos_ = front;
        if (c.type == ObjectType::Goal) {
          out.terminated = true;
          out.reward = success_reward(step_count_, max_steps_);
        } else if (c.type == ObjectType::Lava) {
          out.terminated = true;
        }
      }
      break;
    case Action::Toggle:
      if (front_inside) {
        Cell& c = grid_.at(front);
        // A locked door needs a key of its colour; nothing is ever carried here.
        if (c.type == ObjectType::Door && c.state != DoorState::Locked) {
          c.state = c.state == DoorState::Open ? DoorState::Closed : DoorState::Open;
        }
      }
      break;
    case Action::Pickup:
    case Action::Drop:
    case Action::Done:
      break;
  }
  out.truncated = step_count_ >= max_steps_;
  return out;
}

}  // namespace irvic::env
