// The observation cache behind the stateless frozen-model bonuses: exact keys,
// bounded size, and the wrapped model run on misses only.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "common/bonus/memoized_bonus.h"

using namespace irvic;

namespace {

constexpr int kObsSize = 6;

// b = sum of the observation, and how many observations it was asked for.
class SumModel : public bonus::StateBonusModel {
 public:
  explicit SumModel(int* computed) : computed_(computed) {}
  void compute(const float* obs, int n, float* out) override {
    for (int i = 0; i < n; ++i) {
      float s = 0.0f;
      for (int j = 0; j < kObsSize; ++j) s += obs[i * kObsSize + j] * static_cast<float>(j + 1);
      out[i] = s;
    }
    *computed_ += n;
  }

 private:
  int* computed_;
};

std::vector<float> one_hot(int hot) {
  std::vector<float> v(kObsSize, 0.0f);
  v[static_cast<size_t>(hot)] = 1.0f;
  return v;
}

}  // namespace

TEST(ObservationValueCache, FindsOnlyTheExactObservationsStored) {
  bonus::ObservationValueCache cache(kObsSize, 1 << 16);
  float v = -1.0f;
  EXPECT_FALSE(cache.find(one_hot(2).data(), &v));
  const float first = 7.5f, second = 9.0f;
  cache.insert(one_hot(2).data(), &first);
  cache.insert(one_hot(2).data(), &second);
  ASSERT_TRUE(cache.find(one_hot(2).data(), &v));
  EXPECT_EQ(v, 7.5f) << "the first value stays";
  EXPECT_EQ(cache.size(), 1);
  auto close = one_hot(2);
  close[3] = 1e-7f;
  EXPECT_FALSE(cache.find(close.data(), &v)) << "a key differing in one float is another key";
}

TEST(ObservationValueCache, StopsStoringAtItsCapacityAndStillFindsWhatItHolds) {
  bonus::ObservationValueCache cache(kObsSize, 4 * (kObsSize * 4 + 24));
  ASSERT_EQ(cache.capacity(), 4);
  std::vector<float> obs(kObsSize, 0.0f);
  for (int i = 0; i < 10; ++i) {
    obs[0] = static_cast<float>(i);
    const float value = static_cast<float>(10 * i);
    cache.insert(obs.data(), &value);
  }
  EXPECT_EQ(cache.size(), 4);
  float v = 0.0f;
  obs[0] = 3.0f;
  ASSERT_TRUE(cache.find(obs.data(), &v));
  EXPECT_EQ(v, 30.0f);
  obs[0] = 4.0f;
  EXPECT_FALSE(cache.find(obs.data(), &v));
}

TEST(ObservationValueCache, StoresVectorValues) {
  bonus::ObservationValueCache cache(kObsSize, 1 << 16, 3);
  const float value[3] = {1.0f, -2.0f, 3.5f};
  cache.insert(one_hot(4).data(), value);
  float out[3] = {0, 0, 0};
  ASSERT_TRUE(cache.find(one_hot(4).data(), out));
  EXPECT_EQ(std::vector<float>(out, out + 3), std::vector<float>(value, value + 3));
  EXPECT_FALSE(cache.find(one_hot(3).data(), out));
}

TEST(MemoizedStateBonus, GivesTheModelsValuesAndRunsItOnNewObservationsOnly) {
  int computed = 0;
  bonus::MemoizedStateBonus memo(std::make_unique<SumModel>(&computed), kObsSize, kObsSize);
  std::vector<float> batch;
  for (int hot : {0, 3, 5, 3}) {
    const auto v = one_hot(hot);
    batch.insert(batch.end(), v.begin(), v.end());
  }
  std::vector<float> out(4);
  memo.compute(batch.data(), 4, out.data());
  EXPECT_EQ(out, (std::vector<float>{1.0f, 4.0f, 6.0f, 4.0f}));
  EXPECT_EQ(computed, 3) << "the first batch's 3 distinct observations, the repeated one once";
  std::fill(out.begin(), out.end(), 0.0f);
  memo.compute(batch.data(), 4, out.data());
  EXPECT_EQ(out, (std::vector<float>{1.0f, 4.0f, 6.0f, 4.0f}));
  EXPECT_EQ(computed, 3) << "seen observations come from the cache";
  const auto fresh = one_hot(1);
  float b = 0.0f;
  memo.compute(fresh.data(), 1, &b);
  EXPECT_EQ(b, 2.0f);
  EXPECT_EQ(computed, 4);
  EXPECT_EQ(memo.cache().size(), 4);
  EXPECT_EQ(memo.lookups(), 9);
  EXPECT_EQ(memo.hits(), 5);
}

TEST(MemoizedStateBonus, KeysOnTheLeadingFloatsTheModelReads) {
  // A model of the first 4 floats: observations that differ only after them
  // share one entry (the first one's value).
  int computed = 0;
  bonus::MemoizedStateBonus memo(std::make_unique<SumModel>(&computed), kObsSize, 4);
  auto a = one_hot(1), b = one_hot(1);
  b[5] = 1.0f;  // outside the key
  float va = 0.0f, vb = 0.0f;
  memo.compute(a.data(), 1, &va);
  memo.compute(b.data(), 1, &vb);
  EXPECT_EQ(vb, va);
  EXPECT_EQ(computed, 1);
  EXPECT_EQ(memo.lookups(), 2);
  EXPECT_EQ(memo.hits(), 1);
  EXPECT_THROW(bonus::MemoizedStateBonus(std::make_unique<SumModel>(&computed), kObsSize, kObsSize + 1),
               std::invalid_argument);
  EXPECT_THROW(bonus::MemoizedStateBonus(std::make_unique<SumModel>(&computed), kObsSize, 0), std::invalid_argument);
}
