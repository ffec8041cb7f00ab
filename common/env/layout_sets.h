#pragma once
// Layouts are seeds. Each env config has three fixed, disjoint seed lists:
// train, validation and test. Train layouts that happen to equal a validation
// or test layout are skipped, so held-out layouts are never trained on
// (generated families only: an ASCII map is a single world).
#include <cstdint>
#include <memory>
#include <string>
#include <deque>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "common/env/env_spec.h"

namespace irvic::env {

enum class LayoutSplit { Train, Validation, Test };
const char* split_name(LayoutSplit split);
LayoutSplit split_from_name(const std::string& name);

constexpr uint64_t kValidationSeedBase = uint64_t{1} << 40;
constexpr uint64_t kTestSeedBase = uint64_t{2} << 40;

// Seed of layout `index` of a split: train i -> i, validation -> 2^40 + i, test -> 2^41 + i.
uint64_t layout_seed(LayoutSplit split, uint64_t index);

// Identifies a layout by its world and goal (the agent start is left out:
// spawn variants move it).
uint64_t layout_fingerprint(const Layout& layout);

// How an env picks the layout of each episode.
struct LayoutChoice {
  // List: the layouts `seeds`, in order and cycling (evaluation on a set chosen after training).
  enum class Mode { Fixed, Split, List };
  Mode mode = Mode::Split;
  uint64_t fixed_seed = 0;                 // Mode::Fixed: every episode on this layout
  LayoutSplit split = LayoutSplit::Train;  // Mode::Split
  bool sequential = false;                 // cycle through the split in order (evaluation) instead of at random
  // Train split: a fresh layout per episode, its index drawn from the whole
  // train seed range [0, 2^40) instead of the first train_size.
  bool fresh = false;
  uint64_t train_size = 10000;
  uint64_t validation_size = 128;
  uint64_t test_size = 256;
  std::vector<uint64_t> seeds;  // Mode::List

  uint64_t split_size() const;
};

// Generates layouts by seed and keeps up to `capacity` of them, dropping the
// oldest first. A hit costs one hash lookup and no allocation.
class LayoutCache {
 public:
  LayoutCache(const LayoutGenerator& generator, size_t capacity);
  const Layout& get(uint64_t seed) { return entry(seed).layout; }
  uint64_t fingerprint(uint64_t seed) { return entry(seed).fingerprint; }
  uint64_t generated() const { return generated_; }
  size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    uint64_t fingerprint = 0;
    Layout layout;
  };
  Entry& entry(uint64_t seed);

  const LayoutGenerator& generator_;
  size_t capacity_;
  std::unordered_map<uint64_t, Entry> entries_;
  std::deque<uint64_t> insertion_order_;
  uint64_t generated_ = 0;
};

// The layouts of one LayoutChoice, shared by the envs of a process.
class LayoutPool {
 public:
  LayoutPool(const EnvSpec& spec, const LayoutChoice& choice, size_t cache_capacity = 16384);

  // Seed of the next episode's layout; `rng` drives random choices.
  uint64_t next_seed(Rng& rng);
  const Layout& layout(uint64_t seed) { return cache_.get(seed); }
  const LayoutChoice& choice() const { return choice_; }
  const LayoutGenerator& generator() const { return *generator_; }
  // Train draws rejected because they equalled a held-out layout.
  uint64_t skipped_held_out() const { return skipped_; }

 private:
  LayoutChoice choice_;
  std::unique_ptr<LayoutGenerator> generator_;
  LayoutCache cache_;
  bool filter_held_out_ = false;
  std::unordered_set<uint64_t> held_out_;
  uint64_t next_index_ = 0;
  uint64_t skipped_ = 0;
};

}  // namespace irvic::env
