#pragma once
// Worlds drawn as text, one character per cell:
//   '#' wall        '.' or ' ' empty     'G' goal
//   'D' closed door '_' open door        'L' locked door   (doors are yellow)
//   '>' 'v' '<' '^' agent start facing east / south / west / north
// Lines starting with ';' are comments. Every row has the same width and the
// border is wall. Without an agent start, the agent spawns uniformly on a free
// cell with a random direction; the goal is optional.
#include <string>

#include "common/env/generator.h"

namespace irvic::env {

// Thrown for a malformed map; the message names the line and column.
class MapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AsciiMap {
  Grid grid;  // walls, doors and goal
  Vec2 agent_pos = kNoPosition;
  int agent_dir = 0;
  Vec2 goal_pos = kNoPosition;
};

// `source` names the text in error messages (a path, or "maze15").
AsciiMap parse_ascii_map(const std::string& text, const std::string& source);
AsciiMap load_ascii_map(const std::string& path);

// The 15x15 maze of the paper's heatmaps, shipped as configs/maps/maze15.txt
// and compiled in.
const std::string& maze15_text();

class MapGenerator final : public LayoutGenerator {
 public:
  explicit MapGenerator(AsciiMap map, int max_steps = 100);
  Layout generate(RandomSource& rng) const override;
  int default_max_steps() const override { return max_steps_; }
  int width() const override { return map_.grid.width(); }
  int height() const override { return map_.grid.height(); }

 private:
  AsciiMap map_;
  int max_steps_;
};

}  // namespace irvic::env
