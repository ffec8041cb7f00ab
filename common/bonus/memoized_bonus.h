#pragma once
// A stateless frozen-model bonus (IR-VIC, DIAYN, random network: b is a
// function of the single current observation) computed once per distinct
// value of what the model reads: the leading key_floats of the observation
// (for the option models the view and the direction, not the position or
// the goal). A 3x3 egocentric view takes few distinct values on a MultiRoom
// task, so after the first episodes the frozen model barely runs; keyed on
// the whole observation it still ran on most steps of fresh layouts (the
// position is in it) and was the actors' largest cost.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "common/bonus/state_bonus.h"

namespace irvic::bonus {

// How many leading floats of an observation hold the view and the direction
// (all a frozen option encoder's first step, or InfoBot's GRU input, reads):
// the memo key of the models that read only those.
int view_and_direction_floats(const env::ObservationLayout& layout);

// Open-addressing map from a key's exact bytes (key_size floats) to
// value_size floats. Fixed
// capacity: once the table is half full, new observations are looked up but
// not stored (their values are computed every time), so memory stays bounded
// whatever the view size.
class ObservationValueCache {
 public:
  ObservationValueCache(int key_size, int64_t max_bytes, int value_size = 1);
  // The stored value of key (value_size floats into value), or false.
  bool find(const float* key, float* value) const;
  // Stores key -> value (value_size floats) unless key is already there or the table is full.
  void insert(const float* key, const float* value);
  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }
  int key_size() const { return key_size_; }
  void clear();

 private:
  uint64_t hash(const float* key) const;
  int64_t slot_of(const float* key, uint64_t h) const;  // key's slot, or the empty one where it would go

  int key_size_;
  int value_size_;
  int64_t slots_;  // a power of two, twice the capacity
  int64_t capacity_;
  int64_t size_ = 0;
  std::vector<uint64_t> hashes_;  // per slot; 0 marks an empty slot (a hash of 0 is stored as 1)
  std::vector<int64_t> entry_;    // per slot: index into keys_ / values_
  std::vector<float> keys_;       // [capacity][key size]
  std::vector<float> values_;     // [capacity][value size]
};

class MemoizedStateBonus final : public StateBonusModel {
 public:
  // model must be stateless, its compute() a function of the first
  // key_floats of each observation alone (of observation_size). max_bytes
  // bounds the stored keys.
  MemoizedStateBonus(std::unique_ptr<StateBonusModel> model, int observation_size, int key_floats,
                     int64_t max_bytes = 8 << 20);
  void compute(const float* obs, int n, float* out) override;
  const ObservationValueCache& cache() const { return cache_; }
  // Observations scored, and how many of them came from the cache.
  int64_t lookups() const { return lookups_; }
  int64_t hits() const { return hits_; }
  BonusCacheCounts cache_counts() const override { return {lookups_, hits_}; }

 private:
  std::unique_ptr<StateBonusModel> model_;
  int observation_size_;
  int64_t lookups_ = 0, hits_ = 0;
  ObservationValueCache cache_;
  // This batch's missed keys -> their index in misses_ (exact as floats below
  // 2^24), so a key missed twice in one batch is computed once.
  ObservationValueCache batch_misses_;
  std::vector<int> misses_;
  std::vector<std::pair<int, int>> repeats_;  // (observation, index in misses_)
  std::vector<float> miss_obs_;
  std::vector<float> miss_values_;
};

}  // namespace irvic::bonus
