#pragma once
// What an environment is: a generator family with its parameters, the view,
// and the episode variants the experiments need.
#include <memory>
#include <string>

#include "common/env/generator.h"

namespace irvic::env {

enum class Family { MultiRoom, FourRooms, Map };

// Where the agent starts an episode.
enum class Spawn {
  Layout,     // where the generator put it (MiniGrid's behaviour)
  FirstRoom,  // uniformly on a free cell of room 0 (MultiRoom), random direction
  Anywhere,   // uniformly on any free cell, random direction
};

struct EnvSpec {
  Family family = Family::MultiRoom;
  // MultiRoom
  int min_rooms = 2;
  int max_rooms = 2;
  int max_room_size = 6;
  int grid_size = 25;  // MultiRoom grid side; FourRooms side is 19
  // Map: "maze15" (compiled in) or a path to an ASCII map file
  std::string map;

  int view_size = 7;
  int max_steps = 0;  // 0: the family's MiniGrid default
  bool doors_open = false;
  Spawn spawn = Spawn::Layout;
  // false: no goal and fixed-length episodes of max_steps (option pretraining)
  bool goal = true;
  // -1: the direction the layout or spawn draws; 0..3: every episode starts facing it.
  int start_direction = -1;
  // Each step ends the episode (truncated, no reward) with this probability.
  double random_cutoff_prob = 0.0;

  // Canonical name, e.g. "MultiRoom-N6-S25-V3" or "FourRooms".
  std::string name() const;
  // Throws std::invalid_argument naming the field that is wrong.
  void validate() const;
};

// "MultiRoom-N6-S25", "MultiRoom-N2-S6-V3" (3x3 view), "FourRooms",
// "Maze15", "Map:path/to/file". Throws with the accepted forms otherwise.
EnvSpec env_spec_from_name(const std::string& name);

std::unique_ptr<LayoutGenerator> make_generator(const EnvSpec& spec);

// The time limit an episode of this spec runs under.
int episode_max_steps(const EnvSpec& spec, const LayoutGenerator& generator);

const char* spawn_name(Spawn s);
Spawn spawn_from_name(const std::string& name);

}  // namespace irvic::env
