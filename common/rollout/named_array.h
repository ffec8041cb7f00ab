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

inline const NamedArray& find_array(const std::vector<NamedArray>& arrays, const std::string& name) {
  for (const auto& a : arrays) {
    if (a.name == name) return a;
  }
  throw std::out_of_range("no array named '" + name + "'");
}

}  // namespace irvic::rollout
