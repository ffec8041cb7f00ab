#include "common/env/env_spec.h"

#include <regex>
#include <stdexcept>

#include "common/env/ascii_map.h"
#include "common/env/view.h"

namespace irvic::env {

std::string EnvSpec::name() const {
  std::string base;
  switch (family) {
    case Family::MultiRoom:
      base = "MultiRoom-N" + std::to_string(max_rooms) + "-S" + std::to_string(max_room_size);
      if (min_rooms != max_rooms) base += "-Nmin" + std::to_string(min_rooms);
      if (grid_size != 25) base += "-G" + std::to_string(grid_size);
      break;
    case Family::FourRooms:
      base = "FourRooms";
      break;
    case Family::Map:
      base = map == "maze15" ? "Maze15" : "Map:" + map;
      break;
  }
  if (view_size != 7) base += "-V" + std::to_string(view_size);
  return base;
}

void EnvSpec::validate() const {
  check_view_size(view_size);
  if (max_steps < 0) throw std::invalid_argument("env.max_steps must be >= 0 (0 = default), got " + std::to_string(max_steps));
  if (!goal && max_steps == 0) {
    throw std::invalid_argument("env.goal = false needs env.max_steps, the fixed episode length H");
  }
  if (spawn == Spawn::FirstRoom && family != Family::MultiRoom) {
    throw std::invalid_argument("env.spawn = first_room needs the MultiRoom family (only it has rooms)");
  }
  if (start_direction < -1 || start_direction >= kNumDirections) {
    throw std::invalid_argument("env.start_direction must be -1 (drawn) or 0..3 (east, south, west, north), got " +
                                std::to_string(start_direction));
  }
  if (!(random_cutoff_prob >= 0.0 && random_cutoff_prob < 1.0)) {
    throw std::invalid_argument("env.random_cutoff_prob must be in [0, 1), got " + std::to_string(random_cutoff_prob));
  }
  if (family == Family::Map && map.empty()) throw std::invalid_argument("env.map must name a map for the Map family");
  make_generator(*this);  // validates the family's own parameters
}

EnvSpec env_spec_from_name(const std::string& name) {
  static const std::regex multiroom(R"(MultiRoom-N(\d+)-S(\d+)(-V(\d+))?)");
  static const std::regex four_rooms(R"(FourRooms(-V(\d+))?)");
  static const std::regex maze(R"(Maze15(-V(\d+))?)");
  std::smatch m;
  EnvSpec spec;
  if (std::regex_match(name, m, multiroom)) {
    spec.family = Family::MultiRoom;
    spec.min_rooms = spec.max_rooms = std::stoi(m[1]);
    spec.max_room_size = std::stoi(m[2]);
    if (m[4].matched) spec.view_size = std::stoi(m[4]);
  } else if (std::regex_match(name, m, four_rooms)) {
    spec.family = Family::FourRooms;
    if (m[2].matched) spec.view_size = std::stoi(m[2]);
  } else if (std::regex_match(name, m, maze)) {
    spec.family = Family::Map;
    spec.map = "maze15";
    if (m[2].matched) spec.view_size = std::stoi(m[2]);
  } else if (name.rfind("Map:", 0) == 0 && name.size() > 4) {
    spec.family = Family::Map;
    spec.map = name.substr(4);
  } else {
    throw std::invalid_argument("unknown env name '" + name +
                                "' (use MultiRoom-N<rooms>-S<max side>[-V<view>], FourRooms[-V<view>], "
                                "Maze15[-V<view>] or Map:<path>)");
  }
  spec.validate();
  return spec;
}

std::unique_ptr<LayoutGenerator> make_generator(const EnvSpec& spec) {
  switch (spec.family) {
    case Family::MultiRoom:
      return std::make_unique<MultiRoomGenerator>(spec.min_rooms, spec.max_rooms, spec.max_room_size,
                                                  spec.grid_size, spec.grid_size);
    case Family::FourRooms:
      return std::make_unique<FourRoomsGenerator>();
    case Family::Map:
      return std::make_unique<MapGenerator>(
          spec.map == "maze15" ? parse_ascii_map(maze15_text(), "maze15") : load_ascii_map(spec.map));
  }
  throw std::invalid_argument("unknown env family");
}

int episode_max_steps(const EnvSpec& spec, const LayoutGenerator& generator) {
  return spec.max_steps > 0 ? spec.max_steps : generator.default_max_steps();
}

const char* spawn_name(Spawn s) {
  switch (s) {
    case Spawn::Layout: return "layout";
    case Spawn::FirstRoom: return "first_room";
    case Spawn::Anywhere: return "anywhere";
  }
  return "?";
}

Spawn spawn_from_name(const std::string& name) {
  if (name == "layout") return Spawn::Layout;
  if (name == "first_room") return Spawn::FirstRoom;
  if (name == "anywhere") return Spawn::Anywhere;
  throw std::invalid_argument("unknown spawn '" + name + "' (use layout, first_room or anywhere)");
}

}  // namespace irvic::env
