#pragma once
// Layout generators: MultiRoom and FourRooms with MiniGrid's exact algorithms,
// and worlds read from ASCII maps.
#include <memory>
#include <string>

#include "common/env/layout.h"
#include "common/env/random.h"

namespace irvic::env {

class LayoutGenerator {
 public:
  virtual ~LayoutGenerator() = default;
  virtual Layout generate(RandomSource& rng) const = 0;
  // MiniGrid's time limit for this family.
  virtual int default_max_steps() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;
};

class MultiRoomGenerator final : public LayoutGenerator {
 public:
  MultiRoomGenerator(int min_rooms, int max_rooms, int max_room_size, int width = 25, int height = 25);
  Layout generate(RandomSource& rng) const override;
  int default_max_steps() const override { return 20 * max_rooms_; }
  int width() const override { return width_; }
  int height() const override { return height_; }

 private:
  bool place_room(int rooms_left, std::vector<Room>& chain, int entry_wall, Vec2 door, RandomSource& rng) const;

  int min_rooms_, max_rooms_, max_room_size_, width_, height_;
};

class FourRoomsGenerator final : public LayoutGenerator {
 public:
  explicit FourRoomsGenerator(int size = 19);
  Layout generate(RandomSource& rng) const override;
  int default_max_steps() const override { return 100; }
  int width() const override { return size_; }
  int height() const override { return size_; }

 private:
  int size_;
};

}  // namespace irvic::env
