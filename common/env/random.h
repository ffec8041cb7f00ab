#pragma once
// The one interface through which layout generators draw random integers, the
// project's seeded engine behind it, and a scripted source that replays
// recorded draws (MiniGrid conformance fixtures).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace irvic::env {

// Where in a generator a draw is requested (the fixtures record it as `site`).
enum class DrawSite : uint8_t {
  TopLevel = 0,        // MultiRoom room count and chain corner; FourRooms gaps
  TopLevelChoice = 1,  // MultiRoom door colour
  Room = 2,            // room size, offset along the entry wall, exit-door offset
  RoomChoice = 3,      // which wall gets the exit door
  Position = 4,        // object/agent position sampling
  Direction = 5,       // agent start direction
};

class RandomSource {
 public:
  virtual ~RandomSource() = default;
  // Uniform integer with low <= v < high (MiniGrid's `_rand_int`).
  virtual int uniform_int(int low, int high, DrawSite site) = 0;
};

// xoshiro256** seeded through splitmix64: fast, 256-bit state, identical on
// every platform, so a seed is a layout everywhere.
class Rng final : public RandomSource {
 public:
  struct State {
    uint64_t s[4];
  };

  explicit Rng(uint64_t seed = 0) { seed_with(seed); }
  void seed_with(uint64_t seed);

  uint64_t next_u64() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  uint32_t next_u32() { return static_cast<uint32_t>(next_u64() >> 32); }

  // Uniform in [0, n) without modulo bias (Lemire's multiply-shift).
  uint32_t below(uint32_t n) {
    uint64_t m = uint64_t{next_u32()} * n;
    auto low = static_cast<uint32_t>(m);
    if (low < n) {
      const uint32_t threshold = static_cast<uint32_t>(-n) % n;
      while (low < threshold) {
        m = uint64_t{next_u32()} * n;
        low = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }
  // Uniform double in [0, 1).
  double uniform01() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal();

  int uniform_int(int low, int high, DrawSite site) override;

  State state() const { return State{{s_[0], s_[1], s_[2], s_[3]}}; }
  void set_state(const State& st);

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

// Derives independent seeds (per env, per actor, per purpose) from one run seed.
uint64_t mix_seed(uint64_t seed, uint64_t stream);

struct RecordedDraw {
  int low;
  int high;  // exclusive
  int value;
  DrawSite site;
};

// Replays recorded draws in order and checks that every request asks for the
// recorded range from the recorded site; any mismatch throws ReplayMismatch.
class ScriptedRandom final : public RandomSource {
 public:
  explicit ScriptedRandom(std::vector<RecordedDraw> draws) : draws_(std::move(draws)) {}
  int uniform_int(int low, int high, DrawSite site) override;
  size_t consumed() const { return next_; }
  size_t remaining() const { return draws_.size() - next_; }

 private:
  std::vector<RecordedDraw> draws_;
  size_t next_ = 0;
};

class ReplayMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Counts the draws a generator makes, forwarding to another source.
class CountingRandom final : public RandomSource {
 public:
  explicit CountingRandom(RandomSource& inner) : inner_(inner) {}
  int uniform_int(int low, int high, DrawSite site) override {
    ++count_;
    return inner_.uniform_int(low, high, site);
  }
  uint64_t count() const { return count_; }

 private:
  RandomSource& inner_;
  uint64_t count_ = 0;
};

}  // namespace irvic::env
