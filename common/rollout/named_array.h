#pragma once
// A float array with a name and shape: method state broadcast with the
// parameters, and checkpoint entries.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace irvic::rollout {

struct NamedArray {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<float> values;
};

// A count as two floats, its high and low 24 bits, which a float holds
// exactly (a lone float loses counts above 2^24); appended to `out`.
inline void append_count(uint64_t count, std::vector<float>& out) {
  out.push_back(static_cast<float>(count >> 24));
  out.push_back(static_cast<float>(count & 0xffffff));
}
// The count append_count wrote at values[0], values[1].
inline uint64_t read_count(const float* values) {
  return (static_cast<uint64_t>(values[0]) << 24) + static_cast<uint64_t>(values[1]);
}

inline const NamedArray& find_array(const std::vector<NamedArray>& arrays, const std::string& name) {
  for (const auto& a : arrays) {
    if (a.name == name) return a;
  }
  throw std::out_of_range("no array named '" + name + "'");
}

}  // namespace irvic::rollout
