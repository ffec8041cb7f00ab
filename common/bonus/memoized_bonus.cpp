#include "common/bonus/memoized_bonus.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace irvic::bonus {

ObservationValueCache::ObservationValueCache(int observation_size, int64_t max_bytes)
    : observation_size_(observation_size) {
  if (observation_size <= 0) throw std::invalid_argument("observation cache: the observation size must be positive");
  const int64_t entry_bytes = static_cast<int64_t>(observation_size) * static_cast<int64_t>(sizeof(float)) + 24;
  const int64_t entries = std::max<int64_t>(1, max_bytes / entry_bytes);
  slots_ = 2;
  while (slots_ < 2 * entries) slots_ *= 2;
  capacity_ = slots_ / 2;
  hashes_.assign(static_cast<size_t>(slots_), 0);
  entry_.assign(static_cast<size_t>(slots_), -1);
  keys_.reserve(static_cast<size_t>(std::min<int64_t>(capacity_, 4096)) * observation_size);
  values_.reserve(static_cast<size_t>(std::min<int64_t>(capacity_, 4096)));
}

uint64_t ObservationValueCache::hash(const float* obs) const {
  // FNV-1a over the 32-bit words, then a 64-bit finalizer (splitmix64).
  uint64_t h = 1469598103934665603ull;
  for (int i = 0; i < observation_size_; ++i) {
    uint32_t w;
    std::memcpy(&w, obs + i, sizeof(w));
    h = (h ^ w) * 1099511628211ull;
  }
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h == 0 ? 1 : h;
}

int64_t ObservationValueCache::slot_of(const float* obs, uint64_t h) const {
  const size_t bytes = sizeof(float) * static_cast<size_t>(observation_size_);
  for (int64_t s = static_cast<int64_t>(h & static_cast<uint64_t>(slots_ - 1));; s = (s + 1) & (slots_ - 1)) {
    const uint64_t stored = hashes_[static_cast<size_t>(s)];
    if (stored == 0) return s;
    if (stored == h &&
        std::memcmp(keys_.data() + entry_[static_cast<size_t>(s)] * observation_size_, obs, bytes) == 0) {
      return s;
    }
  }
}

bool ObservationValueCache::find(const float* obs, float* value) const {
  const int64_t s = slot_of(obs, hash(obs));
  if (hashes_[static_cast<size_t>(s)] == 0) return false;
  *value = values_[static_cast<size_t>(entry_[static_cast<size_t>(s)])];
  return true;
}

void ObservationValueCache::insert(const float* obs, float value) {
  if (size_ >= capacity_) return;
  const uint64_t h = hash(obs);
  const int64_t s = slot_of(obs, h);
  if (hashes_[static_cast<size_t>(s)] != 0) return;
  hashes_[static_cast<size_t>(s)] = h;
  entry_[static_cast<size_t>(s)] = size_;
  keys_.insert(keys_.end(), obs, obs + observation_size_);
  values_.push_back(value);
  ++size_;
}

MemoizedStateBonus::MemoizedStateBonus(std::unique_ptr<StateBonusModel> model, int observation_size,
                                       int64_t max_bytes)
    : model_(std::move(model)), observation_size_(observation_size), cache_(observation_size, max_bytes) {
  if (!model_) throw std::invalid_argument("MemoizedStateBonus needs a model");
}

void MemoizedStateBonus::compute(const float* obs, int n, float* out) {
  const size_t obs_size = static_cast<size_t>(observation_size_);
  misses_.clear();
  for (int i = 0; i < n; ++i) {
    if (!cache_.find(obs + i * obs_size, out + i)) misses_.push_back(i);
  }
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
    cache_.insert(miss_obs_.data() + j * obs_size, miss_values_[j]);
  }
}

}  // namespace irvic::bonus
