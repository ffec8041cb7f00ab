#pragma once
// What a learner method keeps in a checkpoint beyond its parameters, typed:
// float arrays (optimizer moments, the inference network), exact counts
// (updates, episodes, the option count) and real-valued histories kept at
// full precision, so that a resumed run continues exactly where it stopped.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/rollout/named_array.h"

namespace irvic::rollout {

struct NamedCount {
  std::string name;
  uint64_t count = 0;
};

struct NamedValues {
  std::string name;
  std::vector<double> values;
};

struct MethodState {
  std::vector<NamedArray> arrays;
  std::vector<NamedCount> counts;
  std::vector<NamedValues> values;

  void add_array(const std::string& name, const float* data, int64_t size) {
    arrays.push_back({name, {size}, std::vector<float>(data, data + size)});
  }
  void add_count(const std::string& name, uint64_t count) { counts.push_back({name, count}); }
  template <typename Container>
  void add_values(const std::string& name, const Container& v) {
    values.push_back({name, std::vector<double>(v.begin(), v.end())});
  }

  const NamedArray* find_array(const std::string& name) const { return find(arrays, name); }
  const NamedCount* find_count(const std::string& name) const { return find(counts, name); }
  const NamedValues* find_values(const std::string& name) const { return find(values, name); }
  const NamedArray& array(const std::string& name) const { return must(find_array(name), "array", name); }
  uint64_t count(const std::string& name) const { return must(find_count(name), "count", name).count; }
  const std::vector<double>& values_of(const std::string& name) const {
    return must(find_values(name), "values", name).values;
  }

 private:
  template <typename T>
  static const T* find(const std::vector<T>& entries, const std::string& name) {
    for (const auto& e : entries) {
      if (e.name == name) return &e;
    }
    return nullptr;
  }
  template <typename T>
  static const T& must(const T* entry, const char* kind, const std::string& name) {
    if (!entry) {
      throw std::invalid_argument("checkpoint: no " + std::string(kind) + " named '" + name +
                                  "' in the method state (a checkpoint of another method or version?)");
    }
    return *entry;
  }
};

}  // namespace irvic::rollout
