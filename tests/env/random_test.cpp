#include <gtest/gtest.h>

#include <vector>

#include "common/env/random.h"

using namespace irvic::env;

TEST(RandomTest, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(123), b(123), c(124);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    differs = differs || x != c.next_u64();
  }
  EXPECT_TRUE(differs);
}

// Layouts are seeds: the engine's output must never change silently, on any
// platform. Values from xoshiro256** seeded by splitmix64 (reference algorithms).
TEST(RandomTest, StreamIsPinned) {
  Rng rng(2024);
  EXPECT_EQ(rng.next_u64(), 1029197146548041518ull);
  EXPECT_EQ(rng.next_u64(), 14427268137155694693ull);
  Rng zero(0);
  EXPECT_EQ(zero.uniform_int(0, 1000000, DrawSite::TopLevel), 601262);
}

TEST(RandomTest, UniformIntStaysInRangeAndCoversIt) {
  Rng rng(5);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const int v = rng.uniform_int(-3, 4, DrawSite::Position);
    ASSERT_GE(v, -3);
    ASSERT_LT(v, 4);
    ++counts[v + 3];
  }
  for (int c : counts) {
    EXPECT_GT(c, 9000);
    EXPECT_LT(c, 11000);
  }
}

TEST(RandomTest, EmptyRangeIsAnError) {
  Rng rng(1);
  EXPECT_THROW(rng.uniform_int(3, 3, DrawSite::Room), std::invalid_argument);
  EXPECT_THROW(rng.uniform_int(4, 3, DrawSite::Room), std::invalid_argument);
}

TEST(RandomTest, StateRoundTripResumesTheStream) {
  Rng rng(99);
  for (int i = 0; i < 10; ++i) rng.next_u64();
  const Rng::State saved = rng.state();
  const uint64_t next = rng.next_u64();
  Rng other(1);
  other.set_state(saved);
  EXPECT_EQ(other.next_u64(), next);
  EXPECT_THROW(other.set_state(Rng::State{{0, 0, 0, 0}}), std::invalid_argument);
}

TEST(RandomTest, Uniform01IsInTheUnitInterval) {
  Rng rng(3);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
}

TEST(RandomTest, ScriptedSourceReplaysAndChecksRangesAndSites) {
  ScriptedRandom s({{0, 5, 3, DrawSite::TopLevel}, {1, 9, 8, DrawSite::Position}});
  EXPECT_EQ(s.uniform_int(0, 5, DrawSite::TopLevel), 3);
  EXPECT_THROW(s.uniform_int(1, 10, DrawSite::Position), ReplayMismatch);  // wrong range
  EXPECT_THROW(s.uniform_int(1, 9, DrawSite::Direction), ReplayMismatch);  // wrong site
  EXPECT_EQ(s.uniform_int(1, 9, DrawSite::Position), 8);
  EXPECT_EQ(s.remaining(), 0u);
  EXPECT_THROW(s.uniform_int(0, 2, DrawSite::TopLevel), ReplayMismatch);  // script exhausted
}

TEST(RandomTest, MixSeedGivesDistinctStreams) {
  EXPECT_NE(mix_seed(1, 0), mix_seed(1, 1));
  EXPECT_NE(mix_seed(1, 0), mix_seed(2, 0));
  EXPECT_EQ(mix_seed(7, 3), mix_seed(7, 3));
}
