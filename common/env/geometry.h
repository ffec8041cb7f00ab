#pragma once
// Positions and directions. x is the column (grows rightwards), y the row (grows downwards).
namespace irvic::env {

struct Vec2 {
  int x = 0;
  int y = 0;
  friend constexpr bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
  friend constexpr bool operator!=(Vec2 a, Vec2 b) { return !(a == b); }
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator*(int k, Vec2 a) { return {k * a.x, k * a.y}; }
};

constexpr Vec2 kNoPosition{-1, -1};

// Direction 0 east (+x), 1 south (+y), 2 west (-x), 3 north (-y).
constexpr int kNumDirections = 4;
constexpr Vec2 kForward[kNumDirections] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
// The agent's right-hand side on a y-down screen: (-f.y, f.x).
constexpr Vec2 kRight[kNumDirections] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};

constexpr int turn_left(int dir) { return (dir + 3) & 3; }
constexpr int turn_right(int dir) { return (dir + 1) & 3; }

enum class Action : int { Left = 0, Right = 1, Forward = 2, Pickup = 3, Drop = 4, Toggle = 5, Done = 6 };
constexpr int kNumActions = 7;

}  // namespace irvic::env
