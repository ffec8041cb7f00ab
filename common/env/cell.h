#pragma once
// World objects as MiniGrid encodes them: a cell is (type, colour, state), uint8 each.
#include <cstdint>

namespace irvic::env {

enum class ObjectType : uint8_t {
  Unseen = 0, Empty = 1, Wall = 2, Floor = 3, Door = 4, Key = 5,
  Ball = 6, Box = 7, Goal = 8, Lava = 9, Agent = 10,
};
constexpr int kNumObjectTypes = 11;

enum class Colour : uint8_t { Red = 0, Green = 1, Blue = 2, Purple = 3, Yellow = 4, Grey = 5 };
constexpr int kNumColours = 6;

// MiniGrid picks random colours from the alphabetically sorted name list,
// which is not the encoding order above.
constexpr Colour kColoursAlphabetical[kNumColours] = {
    Colour::Blue, Colour::Green, Colour::Grey, Colour::Purple, Colour::Red, Colour::Yellow};

enum class DoorState : uint8_t { Open = 0, Closed = 1, Locked = 2 };
constexpr int kNumDoorStates = 3;

struct Cell {
  ObjectType type = ObjectType::Empty;
  Colour colour = Colour::Red;
  DoorState state = DoorState::Open;

  friend constexpr bool operator==(Cell a, Cell b) {
    return a.type == b.type && a.colour == b.colour && a.state == b.state;
  }
  friend constexpr bool operator!=(Cell a, Cell b) { return !(a == b); }
};

// Arrays of cells are sent as raw bytes (3 per cell).
static_assert(sizeof(Cell) == 3, "Cell must be three bytes");

constexpr Cell kEmptyCell{ObjectType::Empty, Colour::Red, DoorState::Open};
constexpr Cell kUnseenCell{ObjectType::Unseen, Colour::Red, DoorState::Open};
constexpr Cell kWallCell{ObjectType::Wall, Colour::Grey, DoorState::Open};
constexpr Cell kGoalCell{ObjectType::Goal, Colour::Green, DoorState::Open};
constexpr Cell door_cell(Colour colour, DoorState state) { return Cell{ObjectType::Door, colour, state}; }

// Sight passes through everything except walls and doors that are not open.
constexpr bool is_transparent(Cell c) {
  if (c.type == ObjectType::Wall) return false;
  if (c.type == ObjectType::Door) return c.state == DoorState::Open;
  return true;
}

// Cells the agent may stand on.
constexpr bool can_overlap(Cell c) {
  switch (c.type) {
    case ObjectType::Empty:
    case ObjectType::Goal:
    case ObjectType::Floor:
    case ObjectType::Lava:
      return true;
    case ObjectType::Door:
      return c.state == DoorState::Open;
    default:
      return false;
  }
}

const char* colour_name(Colour c);
const char* object_type_name(ObjectType t);

}  // namespace irvic::env
