#include "common/env/layout_sets.h"

#include <algorithm>
#include <stdexcept>

namespace irvic::env {

const char* split_name(LayoutSplit split) {
  switch (split) {
    case LayoutSplit::Train: return "train";
    case LayoutSplit::Validation: return "validation";
    case LayoutSplit::Test: return "test";
  }
  return "?";
}

LayoutSplit split_from_name(const std::string& name) {
  if (name == "train") return LayoutSplit::Train;
  if (name == "validation") return LayoutSplit::Validation;
  if (name == "test") return LayoutSplit::Test;
  throw std::invalid_argument("unknown layout split '" + name + "' (use train, validation or test)");
}

uint64_t layout_seed(LayoutSplit split, uint64_t index) {
  if (index >= kValidationSeedBase) throw std::out_of_range("layout index too large: " + std::to_string(index));
  switch (split) {
    case LayoutSplit::Train: return index;
    case LayoutSplit::Validation: return kValidationSeedBase + index;
    case LayoutSplit::Test: return kTestSeedBase + index;
  }
  return index;
}

uint64_t layout_fingerprint(const Layout& layout) {
  // FNV-1a over the cells and the goal position.
  uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&h](uint64_t byte) {
    h ^= byte;
    h *= 0x100000001b3ull;
  };
  mix(static_cast<uint64_t>(layout.grid.width()));
  mix(static_cast<uint64_t>(layout.grid.height()));
  for (const Cell& c : layout.grid.cells()) {
    mix(static_cast<uint64_t>(c.type));
    mix(static_cast<uint64_t>(c.colour));
    mix(static_cast<uint64_t>(c.state));
  }
  mix(static_cast<uint64_t>(layout.goal_pos.x + 1));
  mix(static_cast<uint64_t>(layout.goal_pos.y + 1));
  return h;
}

uint64_t LayoutChoice::split_size() const {
  switch (split) {
    case LayoutSplit::Train: return train_size;
    case LayoutSplit::Validation: return validation_size;
    case LayoutSplit::Test: return test_size;
  }
  return 0;
}

LayoutCache::LayoutCache(const LayoutGenerator& generator, size_t capacity)
    : generator_(generator), capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("layout cache capacity must be positive");
  entries_.reserve(std::min<size_t>(capacity, 1 << 16));
}

LayoutCache::Entry& LayoutCache::entry(uint64_t seed) {
  auto it = entries_.find(seed);
  if (it != entries_.end()) return it->second;
  if (entries_.size() >= capacity_) {
    entries_.erase(insertion_order_.front());
    insertion_order_.pop_front();
  }
  Rng rng(seed);
  Entry e;
  e.layout = generator_.generate(rng);
  e.fingerprint = layout_fingerprint(e.layout);
  ++generated_;
  insertion_order_.push_back(seed);
  return entries_.emplace(seed, std::move(e)).first->second;
}

namespace {
// Fresh layouts are almost never drawn twice: keep only the few in use.
constexpr size_t kFreshLayoutCacheCapacity = 256;
}  // namespace

LayoutPool::LayoutPool(const EnvSpec& spec, const LayoutChoice& choice, size_t cache_capacity)
    : choice_(choice),
      generator_(make_generator(spec)),
      cache_(*generator_, choice.fresh ? std::min(cache_capacity, kFreshLayoutCacheCapacity) : cache_capacity) {
  if (choice_.fresh && (choice_.mode != LayoutChoice::Mode::Split || choice_.split != LayoutSplit::Train)) {
    throw std::invalid_argument("fresh layouts are drawn from the train split only");
  }
  if (choice_.mode == LayoutChoice::Mode::List && choice_.seeds.empty()) {
    throw std::invalid_argument("a layout list needs at least one seed");
  }
  if (choice_.mode == LayoutChoice::Mode::Split) {
    if (choice_.split_size() == 0) {
      throw std::invalid_argument(std::string("layout split '") + split_name(choice_.split) + "' has size 0");
    }
    // Only generated worlds can repeat across splits; a map is one world.
    filter_held_out_ = choice_.split == LayoutSplit::Train && spec.family != Family::Map;
    if (filter_held_out_) {
      for (uint64_t i = 0; i < choice_.validation_size; ++i) {
        Rng rng(layout_seed(LayoutSplit::Validation, i));
        held_out_.insert(layout_fingerprint(generator_->generate(rng)));
      }
      for (uint64_t i = 0; i < choice_.test_size; ++i) {
        Rng rng(layout_seed(LayoutSplit::Test, i));
        held_out_.insert(layout_fingerprint(generator_->generate(rng)));
      }
    }
  }
}

uint64_t LayoutPool::next_seed(Rng& rng) {
  if (choice_.mode == LayoutChoice::Mode::Fixed) return choice_.fixed_seed;
  if (choice_.mode == LayoutChoice::Mode::List) return choice_.seeds[next_index_++ % choice_.seeds.size()];
  const uint64_t size = choice_.fresh ? kValidationSeedBase : choice_.split_size();
  uint64_t consecutive_skips = 0;
  for (;;) {
    uint64_t index;
    if (choice_.sequential) {
      index = next_index_++ % size;
    } else if (choice_.fresh) {
      index = rng.next_u64() % size;  // size is a power of two: no bias
    } else {
      index = size <= UINT32_MAX ? rng.below(static_cast<uint32_t>(size)) : rng.next_u64() % size;
    }
    const uint64_t seed = layout_seed(choice_.split, index);
    if (!filter_held_out_ || held_out_.count(cache_.fingerprint(seed)) == 0) return seed;
    ++skipped_;
    if (++consecutive_skips > std::clamp<uint64_t>(size, 1000, 1000000)) {
      throw std::runtime_error("train layouts keep equalling validation/test layouts (" + std::to_string(skipped_) +
                               " skipped): this env has too few distinct layouts for disjoint splits");
    }
  }
}

}  // namespace irvic::env
