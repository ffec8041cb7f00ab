// The heatmap tool's bootstrap over blocks of episodes.
#include "tools/heatmap/bootstrap.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace irvic::heatmap;

namespace {

// One option on a 2x1 map; block b adds `info(b)` at cell (0, 0), 1 at (1, 0).
EpisodeBlocks blocks_of(int n, double (*info)(int)) {
  EpisodeBlocks blocks(1, 2, 1, 4);
  for (int b = 0; b < n; ++b) {
    blocks.start_block();
    blocks.add(0, {0, 0}, info(b));
    blocks.add(0, {1, 0}, 1.0);
  }
  return blocks;
}

double left_cell(const CellMap& m) { return m.at({0, 0}); }

}  // namespace

TEST(EpisodeBlocksTest, MapOfWeightedBlocksIsThePerOptionMeanOfTheirSums) {
  EpisodeBlocks blocks = blocks_of(3, [](int b) { return 1.0 + b; });
  EXPECT_NEAR(blocks.map({1, 1, 1}).at({0, 0}), 2.0, 1e-6);
  EXPECT_NEAR(blocks.map({0, 0, 2}).at({0, 0}), 3.0, 1e-6);
  EXPECT_NEAR(blocks.map({1, 1, 1}).at({1, 0}), 1.0, 1e-6);
  EXPECT_THROW(blocks.map({1, 1}), std::invalid_argument);
  EXPECT_THROW(EpisodeBlocks(1, 2, 1, 4).add(0, {0, 0}, 1.0), std::logic_error) << "no block started";
}

TEST(EpisodeBlocksTest, IntervalIsAPointForIdenticalBlocksAndCoversTheEstimateOtherwise) {
  const auto same = blocks_of(8, [](int) { return 2.0; }).interval(left_cell, 200, 1);
  EXPECT_NEAR(same.low, 2.0, 1e-6);
  EXPECT_NEAR(same.high, 2.0, 1e-6);
  // Blocks of 0 and 1 alternating: the mean 0.5, the bootstrap's standard
  // error 0.5 / sqrt(64), so the 95% interval is about 0.5 +- 0.12.
  const auto mixed = blocks_of(64, [](int b) { return static_cast<double>(b % 2); }).interval(left_cell, 2000, 7);
  EXPECT_LT(mixed.low, 0.5);
  EXPECT_GT(mixed.high, 0.5);
  EXPECT_NEAR(mixed.low, 0.5 - 1.96 * 0.5 / 8, 0.04);
  EXPECT_NEAR(mixed.high, 0.5 + 1.96 * 0.5 / 8, 0.04);
  EXPECT_THROW(blocks_of(1, [](int) { return 1.0; }).interval(left_cell, 10, 1), std::invalid_argument);
}
