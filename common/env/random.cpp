#include "common/env/random.h"

#include <cmath>
#include <stdexcept>

namespace irvic::env {
namespace {

uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string range_text(int low, int high) {
  return "[" + std::to_string(low) + ", " + std::to_string(high) + ")";
}

}  // namespace

void Rng::seed_with(uint64_t seed) {
  uint64_t x = seed;
  for (auto& word : s_) word = splitmix64(x);
}

void Rng::set_state(const State& st) {
  if ((st.s[0] | st.s[1] | st.s[2] | st.s[3]) == 0) {
    throw std::invalid_argument("Rng state must not be all zero (xoshiro256** would stay at zero)");
  }
  for (int i = 0; i < 4; ++i) s_[i] = st.s[i];
}

double Rng::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double u1 = 1.0 - uniform01();  // (0, 1]: the log stays finite
  const double u2 = uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  constexpr double kTwoPi = 6.283185307179586;
  spare_normal_ = r * std::sin(kTwoPi * u2);
  has_spare_normal_ = true;
  return r * std::cos(kTwoPi * u2);
}

int Rng::uniform_int(int low, int high, DrawSite) {
  if (high <= low) throw std::invalid_argument("uniform_int: empty range " + range_text(low, high));
  return low + static_cast<int>(below(static_cast<uint32_t>(high - low)));
}

uint64_t mix_seed(uint64_t seed, uint64_t stream) {
  uint64_t x = seed ^ (stream * 0xD1B54A32D192ED03ull);
  splitmix64(x);
  return splitmix64(x);
}

int ScriptedRandom::uniform_int(int low, int high, DrawSite site) {
  const size_t i = next_;
  if (i >= draws_.size()) {
    throw ReplayMismatch("draw " + std::to_string(i) + ": generator asked for " + range_text(low, high) +
                         " but all " + std::to_string(draws_.size()) + " recorded draws are used");
  }
  const RecordedDraw& d = draws_[i];
  if (d.low != low || d.high != high || d.site != site) {
    throw ReplayMismatch("draw " + std::to_string(i) + ": generator asked for " + range_text(low, high) +
                         " at site " + std::to_string(static_cast<int>(site)) + ", recorded " +
                         range_text(d.low, d.high) + " at site " + std::to_string(static_cast<int>(d.site)));
  }
  ++next_;
  return d.value;
}

}  // namespace irvic::env
