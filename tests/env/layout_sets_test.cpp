#include <gtest/gtest.h>

#include <set>
#include <unordered_set>

#include "common/env/layout_sets.h"

using namespace irvic::env;

TEST(LayoutSetsTest, SplitSeedsAreDisjointAndIndexed) {
  std::set<uint64_t> seen;
  for (LayoutSplit split : {LayoutSplit::Train, LayoutSplit::Validation, LayoutSplit::Test}) {
    for (uint64_t i = 0; i < 1000; ++i) EXPECT_TRUE(seen.insert(layout_seed(split, i)).second);
  }
  EXPECT_EQ(layout_seed(LayoutSplit::Train, 5), 5u);
  EXPECT_EQ(layout_seed(LayoutSplit::Validation, 5), kValidationSeedBase + 5);
  EXPECT_EQ(layout_seed(LayoutSplit::Test, 5), kTestSeedBase + 5);
  EXPECT_THROW(layout_seed(LayoutSplit::Train, kValidationSeedBase), std::out_of_range);
  EXPECT_EQ(split_from_name("validation"), LayoutSplit::Validation);
  EXPECT_THROW(split_from_name("dev"), std::invalid_argument);
}

TEST(LayoutSetsTest, ValidationAndTestLayoutsOfNamedConfigsAreDistinct) {
  for (const char* name : {"MultiRoom-N2-S6", "MultiRoom-N3-S4", "MultiRoom-N5-S4", "FourRooms"}) {
    const auto gen = make_generator(env_spec_from_name(name));
    std::unordered_set<uint64_t> prints;
    int layouts = 0;
    for (LayoutSplit split : {LayoutSplit::Validation, LayoutSplit::Test}) {
      for (uint64_t i = 0; i < 128; ++i) {
        Rng rng(layout_seed(split, i));
        prints.insert(layout_fingerprint(gen->generate(rng)));
        ++layouts;
      }
    }
    EXPECT_EQ(static_cast<int>(prints.size()), layouts) << name;
  }
}

namespace {
// One 4x4 room in a 6x6 grid has only a handful of layouts, so train draws
// collide with held-out ones and must be skipped.
EnvSpec one_small_room() {
  EnvSpec spec;
  spec.family = Family::MultiRoom;
  spec.min_rooms = spec.max_rooms = 1;
  spec.max_room_size = 4;
  spec.grid_size = 6;
  return spec;
}

// Fingerprints of the first three validation and test layouts.
std::unordered_set<uint64_t> three_held_out_each(const EnvSpec& spec) {
  const auto gen = make_generator(spec);
  std::unordered_set<uint64_t> held_out;
  for (uint64_t i = 0; i < 3; ++i) {
    for (LayoutSplit split : {LayoutSplit::Validation, LayoutSplit::Test}) {
      Rng rng(layout_seed(split, i));
      held_out.insert(layout_fingerprint(gen->generate(rng)));
    }
  }
  return held_out;
}
}  // namespace

TEST(LayoutSetsTest, TrainDrawsNeverReturnAHeldOutLayout) {
  const EnvSpec spec = one_small_room();
  LayoutChoice choice;
  choice.train_size = 200;
  choice.validation_size = 3;
  choice.test_size = 3;
  LayoutPool pool(spec, choice);
  const auto held_out = three_held_out_each(spec);
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const uint64_t seed = pool.next_seed(rng);
    ASSERT_LT(seed, 200u);
    ASSERT_EQ(held_out.count(layout_fingerprint(pool.layout(seed))), 0u);
  }
  EXPECT_GT(pool.skipped_held_out(), 0u);
}

TEST(LayoutSetsTest, SequentialOrderCyclesThroughTheSplit) {
  LayoutChoice choice;
  choice.split = LayoutSplit::Test;
  choice.test_size = 4;
  choice.sequential = true;
  LayoutPool pool(env_spec_from_name("MultiRoom-N3-S4"), choice);
  Rng rng(0);
  for (int round = 0; round < 2; ++round) {
    for (uint64_t i = 0; i < 4; ++i) EXPECT_EQ(pool.next_seed(rng), layout_seed(LayoutSplit::Test, i));
  }
}

TEST(LayoutSetsTest, FixedModeAlwaysGivesTheSameLayout) {
  LayoutChoice choice;
  choice.mode = LayoutChoice::Mode::Fixed;
  choice.fixed_seed = 77;
  LayoutPool pool(env_spec_from_name("MultiRoom-N2-S6"), choice);
  Rng rng(0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(pool.next_seed(rng), 77u);
}

TEST(LayoutSetsTest, CacheGeneratesEachSeedOnceAndEvictsTheOldest) {
  const FourRoomsGenerator gen;
  LayoutCache cache(gen, 2);
  Rng direct(10);
  const Layout expected = gen.generate(direct);
  EXPECT_EQ(cache.get(10).grid, expected.grid);
  cache.get(10);
  EXPECT_EQ(cache.generated(), 1u);
  cache.get(11);
  cache.get(12);  // evicts 10
  EXPECT_EQ(cache.size(), 2u);
  cache.get(11);
  EXPECT_EQ(cache.generated(), 3u);
  cache.get(10);
  EXPECT_EQ(cache.generated(), 4u);
  EXPECT_EQ(cache.get(10).grid, expected.grid);
}

TEST(LayoutSetsTest, FreshTrainLayoutsComeFromTheWholeSeedRangeAndSkipHeldOutOnes) {
  const EnvSpec spec = one_small_room();
  LayoutChoice choice;
  choice.train_size = 10;  // ignored when fresh
  choice.validation_size = 3;
  choice.test_size = 3;
  choice.fresh = true;
  LayoutPool pool(spec, choice);
  const auto held_out = three_held_out_each(spec);
  Rng rng(1);
  std::unordered_set<uint64_t> seeds;
  for (int i = 0; i < 2000; ++i) {
    const uint64_t seed = pool.next_seed(rng);
    ASSERT_LT(seed, kValidationSeedBase) << "a train seed";
    ASSERT_EQ(held_out.count(layout_fingerprint(pool.layout(seed))), 0u);
    seeds.insert(seed);
  }
  EXPECT_GT(seeds.size(), 1990u) << "a fresh seed nearly every time";
  EXPECT_GT(pool.skipped_held_out(), 0u);

  LayoutChoice bad = choice;
  bad.split = LayoutSplit::Test;
  EXPECT_THROW(LayoutPool(spec, bad), std::invalid_argument) << "held-out splits are fixed lists";
}
