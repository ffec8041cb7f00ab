// The heatmap tool's per-cell averages and FourRooms doorway statistics.
#include "tools/heatmap/cell_map.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace irvic::heatmap;

TEST(CellMapTest, PerOptionMeanAveragesOverTheOptionsThatVisitedACell) {
  std::vector<CellMap> sums(2, CellMap(2, 1)), visits(2, CellMap(2, 1));
  // Cell (0, 0): option 0 saw 3 over 2 visits (1.5), option 1 saw 1 over 4 (0.25).
  sums[0].at({0, 0}) = 3.0;
  visits[0].at({0, 0}) = 2.0;
  sums[1].at({0, 0}) = 1.0;
  visits[1].at({0, 0}) = 4.0;
  const CellMap mean = per_option_mean(sums, visits);
  EXPECT_DOUBLE_EQ(mean.at({0, 0}), (1.5 + 0.25) / 2);
  EXPECT_TRUE(std::isnan(mean.at({1, 0}))) << "a cell no option visited has no value";
  // Only option 1 visits cell (1, 0): its mean alone, not halved.
  sums[1].at({1, 0}) = 2.0;
  visits[1].at({1, 0}) = 1.0;
  EXPECT_DOUBLE_EQ(per_option_mean(sums, visits).at({1, 0}), 2.0);
}

TEST(CellMapTest, NormalizeScalesTheValuedCellsOntoZeroToOne) {
  CellMap m(3, 1);
  m.values = {2.0, 4.0, NAN};
  normalize(m);
  EXPECT_DOUBLE_EQ(m.at({0, 0}), 0.0);
  EXPECT_DOUBLE_EQ(m.at({1, 0}), 1.0);
  EXPECT_TRUE(std::isnan(m.at({2, 0})));
  const auto rows = m.rows();
  EXPECT_TRUE(rows[0][2].is_null()) << "cells without a value are null in the JSON";
}

namespace {

// A 5x5 map whose middle row and column (the doorway cells) hold `door`, the rest 1.
CellMap map_with_doorways(double door) {
  CellMap m(5, 5, 1.0);
  for (int i = 0; i < 5; ++i) {
    m.at({2, i}) = door;
    m.at({i, 2}) = door;
  }
  return m;
}

}  // namespace

TEST(CellMapTest, DoorwayStatisticsSeeBrightDoorwaysAndTypicalOnes) {
  const CellMap bright = map_with_doorways(2.0);
  // 9 doorway cells of 2, 16 others of 1: mean 34 / 25.
  EXPECT_NEAR(doorway_ratio(bright), 2.0 / (34.0 / 25.0), 1e-12);
  // 16 cells below each doorway value, 8 ties beside it, of 24 others.
  EXPECT_NEAR(doorway_percentile(bright), (16.0 + 0.5 * 8.0) / 24.0, 1e-12);
  const CellMap flat = map_with_doorways(1.0);
  EXPECT_NEAR(doorway_ratio(flat), 1.0, 1e-12);
  EXPECT_NEAR(doorway_percentile(flat), 0.5, 1e-12) << "doorways like every other cell sit at the median";
}

namespace {

// 7x7: the middle row and column are doorway cells (`door`), their
// 4-neighbours `beside`, the 16 cells away from them 0, 1, ..., 15.
CellMap map_for_auc(double door, double beside) {
  CellMap m(7, 7, beside);
  double inside = 0.0;
  for (int y = 0; y < 7; ++y) {
    for (int x = 0; x < 7; ++x) {
      if (x == 3 || y == 3) {
        m.at({x, y}) = door;
      } else if (x != 2 && x != 4 && y != 2 && y != 4) {
        m.at({x, y}) = inside++;
      }
    }
  }
  return m;
}

}  // namespace

TEST(CellMapTest, DoorwayAucComparesDoorwaysWithCellsAwayFromThem) {
  EXPECT_NEAR(doorway_auc(map_for_auc(16.0, 100.0)), 1.0, 1e-12) << "the doorways' neighbours do not count";
  EXPECT_NEAR(doorway_auc(map_for_auc(7.5, 0.0)), 0.5, 1e-12) << "above 8 of the 16";
  EXPECT_NEAR(doorway_auc(map_for_auc(15.0, 0.0)), 15.5 / 16, 1e-12) << "a tie counts half";
  EXPECT_NEAR(doorway_auc(map_for_auc(-1.0, 100.0)), 0.0, 1e-12);
  CellMap no_doors = map_for_auc(1.0, 1.0);
  for (int i = 0; i < 7; ++i) no_doors.at({3, i}) = no_doors.at({i, 3}) = NAN;
  EXPECT_TRUE(std::isnan(doorway_auc(no_doors)));
}
