#include "common/bonus/memoized_bonus.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "common/env/geometry.h"

namespace irvic::bonus {

int view_and_direction_floats(const env::ObservationLayout& layout) {
  if (layout.image_offset != 0 || layout.direction_offset != layout.image_size) {
    throw std::logic_error("bonus memo: the observation no longer starts with the view and the direction");
  }
  return layout.direction_offset + env::kNumDirections;
}

ObservationValueCache::ObservationValueCache(int key_size, int64_t max_bytes, int value_size)
    : key_size_(key_size), value_size_(value_size) {
  if (key_size <= 0 || value_size <= 0) {
    throw std::invalid_argument("observation cache: the key and value sizes must be positive");
  }
  const int64_t entry_bytes = static_cast<int64_t>(key_size + value_size) * static_cast<int64_t>(sizeof(float)) + 24;
  const int64_t entries = std::max<int64_t>(1, max_bytes / entry_bytes);
  slots_ = 2;
  while (slots_ < 2 * entries) slots_ *= 2;
  capacity_ = slots_ / 2;
  hashes_.assign(static_cast<size_t>(slots_), 0);
  entry_.assign(static_cast<size_t>(slots_), -1);
  keys_.reserve(static_cast<size_t>(std::min<int64_t>(capacity_, 4096)) * key_size);
  values_.reserve(static_cast<size_t>(std::min<int64_t>(capacity_, 4096)) * value_size);
}

uint64_t ObservationValueCache::hash(const float* key) const {
  // FNV-1a over the 32-bit words, then a 64-bit finalizer (splitmix64).
  uint64_t h = 1469598103934665603ull;
  for (int i = 0; i < key_size_; ++i) {
    uint32_t w;
    std::memcpy(&w, key + i, sizeof(w));
    h = (h ^ w) * 1099511628211ull;
  }
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h == 0 ? 1 : h;
}

int64_t ObservationValueCache::slot_of(const float* key, uint64_t h) const {
  const size_t bytes = sizeof(float) * static_cast<size_t>(key_size_);
  for (int64_t s = static_cast<int64_t>(h & static_cast<uint64_t>(slots_ - 1));; s = (s + 1) & (slots_ - 1)) {
    const uint64_t stored = hashes_[static_cast<size_t>(s)];
    if (stored == 0) return s;
    if (stored == h &&
        std::memcmp(keys_.data() + entry_[static_cast<size_t>(s)] * key_size_, key, bytes) == 0) {
      return s;
    }
  }
}

void ObservationValueCache::clear() {
  if (size_ == 0) return;
  std::fill(hashes_.begin(), hashes_.end(), 0);
  keys_.clear();
  values_.clear();
  size_ = 0;
}

bool ObservationValueCache::find(const float* key, float* value) const {
  const int64_t s = slot_of(key, hash(key));
  if (hashes_[static_cast<size_t>(s)] == 0) return false;
  const float* stored = values_.data() + entry_[static_cast<size_t>(s)] * value_size_;
  std::copy(stored, stored + value_size_, value);
  return true;
}

void ObservationValueCache::insert(const float* key, const float* value) {
  if (size_ >= capacity_) return;
  const uint64_t h = hash(key);
  const int64_t s = slot_of(key, h);
  if (hashes_[static_cast<size_t>(s)] != 0) return;
  hashes_[static_cast<size_t>(s)] = h;
  entry_[static_cast<size_t>(s)] = size_;
  keys_.insert(keys_.end(), key, key + key_size_);
  values_.insert(values_.end(), value, value + value_size_);
  ++size_;
}

MemoizedStateBonus::MemoizedStateBonus(std::unique_ptr<StateBonusModel> model, int observation_size, int key_floats,
                                       int64_t max_bytes)
    : model_(std::move(model)),
      observation_size_(observation_size),
      cache_(key_floats, max_bytes),
      batch_misses_(key_floats, 1) {
  if (!model_) throw std::invalid_argument("MemoizedStateBonus needs a model");
  if (key_floats <= 0 || key_floats > observation_size) {
    throw std::invalid_argument("MemoizedStateBonus: the key (" + std::to_string(key_floats) +
                                " floats) must be a non-empty prefix of the observation (" +
                                std::to_string(observation_size) + " floats)");
  }
}

void MemoizedStateBonus::compute(const float* obs, int n, float* out) {
  const size_t obs_size = static_cast<size_t>(observation_size_);
  misses_.clear();
  repeats_.clear();
  if (batch_misses_.capacity() < n) {
    const int64_t entry_bytes = static_cast<int64_t>(cache_.key_size()) * static_cast<int64_t>(sizeof(float)) + 24;
    batch_misses_ = ObservationValueCache(cache_.key_size(), entry_bytes * n);
  }
  batch_misses_.clear();
  for (int i = 0; i < n; ++i) {
    const float* key = obs + i * obs_size;
    if (cache_.find(key, out + i)) continue;
    float first = 0.0f;
    if (batch_misses_.find(key, &first)) {
      repeats_.emplace_back(i, static_cast<int>(first));
      continue;
    }
    const float index = static_cast<float>(misses_.size());
    batch_misses_.insert(key, &index);
    misses_.push_back(i);
  }
  lookups_ += n;
  hits_ += n - static_cast<int64_t>(misses_.size());
  if (misses_.empty()) return;
  const int k = static_cast<int>(misses_.size());
  miss_obs_.resize(static_cast<size_t>(k) * obs_size);
  miss_values_.resize(static_cast<size_t>(k));
  for (int j = 0; j < k; ++j) {
    std::memcpy(miss_obs_.data() + j * obs_size, obs + misses_[j] * obs_size, sizeof(float) * obs_size);
  }
  model_->compute(miss_obs_.data(), k, miss_values_.data());
  for (int j = 0; j < k; ++j) {
    out[misses_[j]] = miss_values_[j];
    cache_.insert(miss_obs_.data() + j * obs_size, &miss_values_[j]);
  }
  for (const auto& [i, j] : repeats_) out[i] = miss_values_[static_cast<size_t>(j)];
}

}  // namespace irvic::bonus
