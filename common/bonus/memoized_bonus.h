#pragma once
// A stateless frozen-model bonus (IR-VIC, DIAYN, random network: b is a
// function of the single current observation) computed once per distinct
// observation. A 3x3 egocentric view takes few distinct values on a
// MultiRoom task, so after the first episodes the frozen model barely runs;
// it had been the actors' largest cost (N6S25 IR-VIC transfer jobs, two at a
// time on 2 AMD EPYC cores: 801-1011 s before, 545-552 s with this, count's
// 481-526 s).
#include <cstdint>
#include <memory>
#include <vector>

#include "common/bonus/state_bonus.h"

namespace irvic::bonus {

// Open-addressing map from an observation's exact bytes to a float. Fixed
// capacity: once the table is half full, new observations are looked up but
// not stored (their values are computed every time), so memory stays bounded
// whatever the view size.
class ObservationValueCache {
 public:
  ObservationValueCache(int observation_size, int64_t max_bytes);
  // The stored value of obs, or false.
  bool find(const float* obs, float* value) const;
  // Stores obs -> value unless obs is already there or the table is full.
  void insert(const float* obs, float value);
  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }

 private:
  uint64_t hash(const float* obs) const;
  int64_t slot_of(const float* obs, uint64_t h) const;  // obs's slot, or the empty one where it would go

  int observation_size_;
  int64_t slots_;  // a power of two, twice the capacity
  int64_t capacity_;
  int64_t size_ = 0;
  std::vector<uint64_t> hashes_;  // per slot; 0 marks an empty slot (a hash of 0 is stored as 1)
  std::vector<int64_t> entry_;    // per slot: index into keys_ / values_
  std::vector<float> keys_;       // [capacity][observation size]
  std::vector<float> values_;
};

class MemoizedStateBonus final : public StateBonusModel {
 public:
  // model must be stateless: its compute() a function of each observation
  // alone. max_bytes bounds the stored observations.
  MemoizedStateBonus(std::unique_ptr<StateBonusModel> model, int observation_size, int64_t max_bytes = 8 << 20);
  void compute(const float* obs, int n, float* out) override;
  const ObservationValueCache& cache() const { return cache_; }

 private:
  std::unique_ptr<StateBonusModel> model_;
  int observation_size_;
  ObservationValueCache cache_;
  std::vector<int> misses_;
  std::vector<float> miss_obs_;
  std::vector<float> miss_values_;
};

}  // namespace irvic::bonus
