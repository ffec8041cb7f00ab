// MiniGrid's MultiRoom generator, draw for draw, quirks included (see
// shared/design/minigrid_spec.md section 7 and its quirk checklist).
#include <stdexcept>
#include <string>

#include "common/env/generator.h"
#include "common/env/placement.h"

namespace irvic::env {
namespace {

constexpr int kMinRoomSize = 4;
// Walls are numbered 0 east, 1 south, 2 west, 3 north.
constexpr int kWestWall = 2;

}  // namespace

MultiRoomGenerator::MultiRoomGenerator(int min_rooms, int max_rooms, int max_room_size, int width, int height)
    : min_rooms_(min_rooms), max_rooms_(max_rooms), max_room_size_(max_room_size), width_(width), height_(height) {
  if (min_rooms < 1 || max_rooms < min_rooms) {
    throw std::invalid_argument("MultiRoom needs 1 <= min_rooms <= max_rooms, got " + std::to_string(min_rooms) +
                                ", " + std::to_string(max_rooms));
  }
  if (max_room_size < kMinRoomSize) {
    throw std::invalid_argument("MultiRoom max_room_size must be at least 4, got " + std::to_string(max_room_size));
  }
  if (width < kMinRoomSize + 2 || height < kMinRoomSize + 2) {
    throw std::invalid_argument("MultiRoom grid must be at least 6x6, got " + std::to_string(width) + "x" +
                                std::to_string(height));
  }
}

bool MultiRoomGenerator::place_room(int rooms_left, std::vector<Room>& chain, int entry_wall, Vec2 door,
                                    RandomSource& rng) const {
  const int w = rng.uniform_int(kMinRoomSize, max_room_size_ + 1, DrawSite::Room);
  const int h = rng.uniform_int(kMinRoomSize, max_room_size_ + 1, DrawSite::Room);

  Vec2 top;
  if (chain.empty()) {
    top = door;
  } else if (entry_wall == 0) {
    top = {door.x - w + 1, rng.uniform_int(door.y - h + 2, door.y, DrawSite::Room)};
  } else if (entry_wall == 1) {
    top = {rng.uniform_int(door.x - w + 2, door.x, DrawSite::Room), door.y - h + 1};
  } else if (entry_wall == 2) {
    top = {door.x, rng.uniform_int(door.y - h + 2, door.y, DrawSite::Room)};
  } else {
    top = {rng.uniform_int(door.x - w + 2, door.x, DrawSite::Room), door.y};
  }

  if (top.x < 0 || top.y < 0) return false;
  // Quirk: `>=` on the height (bottom row unusable), `>` on the width.
  if (top.x + w > width_ || top.y + h >= height_) return false;

  // Quirk: asymmetric test, and the room being attached to is skipped.
  for (size_t i = 0; i + 1 < chain.size(); ++i) {
    const Room& r = chain[i];
    const bool apart = top.x + w < r.top.x || r.top.x + r.size.x <= top.x || top.y + h < r.top.y ||
                       r.top.y + r.size.y <= top.y;
    if (!apart) return false;
  }

  chain.push_back(Room{top, {w, h}, door, std::nullopt});
  if (rooms_left == 1) return true;

  for (int attempt = 0; attempt < 8; ++attempt) {
    int walls[3];
    int n = 0;
    for (int wall = 0; wall < 4; ++wall) {
      if (wall != entry_wall) walls[n++] = wall;
    }
    const int exit_wall = walls[rng.uniform_int(0, 3, DrawSite::RoomChoice)];
    Vec2 exit;
    if (exit_wall == 0) {
      exit = {top.x + w - 1, top.y + rng.uniform_int(1, h - 1, DrawSite::Room)};
    } else if (exit_wall == 1) {
      exit = {top.x + rng.uniform_int(1, w - 1, DrawSite::Room), top.y + h - 1};
    } else if (exit_wall == 2) {
      exit = {top.x, top.y + rng.uniform_int(1, h - 1, DrawSite::Room)};
    } else {
      exit = {top.x + rng.uniform_int(1, w - 1, DrawSite::Room), top.y};
    }
    if (place_room(rooms_left - 1, chain, (exit_wall + 2) % 4, exit, rng)) break;
  }
  // Quirk: success even when every exit attempt failed; the outer loop retries.
  return true;
}

Layout MultiRoomGenerator::generate(RandomSource& rng) const {
  const int num_rooms = rng.uniform_int(min_rooms_, max_rooms_ + 1, DrawSite::TopLevel);

  std::vector<Room> best;
  std::vector<Room> chain;
  while (static_cast<int>(best.size()) < num_rooms) {
    chain.clear();
    // Quirk: both coordinates use the width.
    Vec2 corner;
    corner.x = rng.uniform_int(0, width_ - 2, DrawSite::TopLevel);
    corner.y = rng.uniform_int(0, width_ - 2, DrawSite::TopLevel);
    place_room(num_rooms, chain, kWestWall, corner, rng);
    if (chain.size() > best.size()) best.swap(chain);
  }

  Layout layout;
  layout.grid = Grid(width_, height_);
  bool have_previous_colour = false;
  Colour previous_colour = Colour::Red;
  for (size_t i = 0; i < best.size(); ++i) {
    Room& room = best[i];
    layout.grid.rectangle_walls(room.top, room.size);
    if (i == 0) continue;
    Colour palette[kNumColours];
    int n = 0;
    for (Colour c : kColoursAlphabetical) {
      if (!have_previous_colour || c != previous_colour) palette[n++] = c;
    }
    const Colour colour = palette[rng.uniform_int(0, n, DrawSite::TopLevelChoice)];
    layout.grid.set(room.entry_door, door_cell(colour, DoorState::Closed));
    best[i - 1].exit_door = room.entry_door;
    previous_colour = colour;
    have_previous_colour = true;
  }

  place_agent(layout, best.front().top, best.front().size, rng);
  layout.goal_pos = place_object(layout, kGoalCell, best.back().top, best.back().size, rng);
  layout.rooms = std::move(best);
  return layout;
}

}  // namespace irvic::env
