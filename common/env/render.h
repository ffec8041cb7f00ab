#pragma once
// Text pictures of worlds, for demos, logs and test failure messages.
#include <string>

#include "common/env/gridworld.h"

namespace irvic::env {

// One character per cell, rows joined by '\n': '#' wall, 'D' closed door,
// '_' open door, 'L' locked door, 'G' goal, '>' 'v' '<' '^' the agent,
// '.' empty. The same legend as ASCII maps, so a render can be loaded back.
std::string render_ascii(const Grid& grid, Vec2 agent_pos = kNoPosition, int agent_dir = 0);
std::string render_ascii(const GridWorld& world);

}  // namespace irvic::env
