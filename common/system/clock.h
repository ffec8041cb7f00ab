#pragma once
// Process-local time and randomness the runtime needs: a monotonic clock for
// deadlines and rates, and OS entropy for ids and tokens no peer may guess.
#include <chrono>
#include <cstdint>
#include <random>

namespace irvic::system {

// Seconds on a monotonic clock (differences only: deadlines, rates).
inline double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// 64 bits from the OS's entropy source.
inline uint64_t os_random_u64() {
  std::random_device rd;
  return (static_cast<uint64_t>(rd()) << 32) ^ rd();
}

}  // namespace irvic::system
