#include <gtest/gtest.h>

#include <cmath>

#include "common/methods/options/option_confusion.h"

using namespace irvic;
using methods::ConfusionReport;
using methods::MergedOptionRule;
using methods::OptionConfusion;

namespace {

// K 3: options 0 and 1 decode as each other half the time, option 2 cleanly.
void add_merged_pair(OptionConfusion& c) {
  const float q0[] = {0.6f, 0.4f, 0.0f}, q1[] = {0.5f, 0.5f, 0.0f}, q2[] = {0.0f, 0.1f, 0.9f};
  c.add(0, q0, 3);
  c.add(0, q1, 3);
  c.add(1, q1, 3);
  c.add(2, q2, 3);
}

ConfusionReport report_with(int k, double pair_01) {
  ConfusionReport r;
  r.num_options = k;
  r.matrix.assign(static_cast<size_t>(k) * k, 0.0);
  for (int i = 0; i < k; ++i) r.matrix[static_cast<size_t>(i) * k + i] = 1.0;
  r.matrix[1] = r.matrix[static_cast<size_t>(k)] = pair_01 / 2;  // C_01, C_10
  r.matrix[0] = 0.7;                                               // C_00 > C_11: option 1 decodes worse
  r.matrix[static_cast<size_t>(k) + 1] = 0.5;
  return r;
}

}  // namespace

TEST(OptionConfusionTest, RowsAreTheMeanDecoderProbabilitiesOfEachDrawnOption) {
  OptionConfusion c(8);
  add_merged_pair(c);
  const ConfusionReport r = c.take(4);
  ASSERT_EQ(r.num_options, 4);
  EXPECT_NEAR(r.at(0, 0), 0.55, 1e-6);
  EXPECT_NEAR(r.at(0, 1), 0.45, 1e-6);
  EXPECT_NEAR(r.at(1, 0), 0.5, 1e-6);
  EXPECT_NEAR(r.at(2, 2), 0.9, 1e-6);
  EXPECT_TRUE(std::isnan(r.at(3, 3))) << "no episode of option 3";
  EXPECT_EQ(r.pair_i, 0);
  EXPECT_EQ(r.pair_j, 1);
  EXPECT_NEAR(r.pair_confusion, 0.95, 1e-6);
  EXPECT_NEAR(r.diagonal_min(), 0.5, 1e-6);
  const ConfusionReport next = c.take(4);
  EXPECT_TRUE(std::isnan(next.at(0, 0))) << "each report covers the episodes since the last";
  EXPECT_TRUE(std::isnan(next.pair_confusion));
}

TEST(OptionConfusionTest, RefusesAnOptionOutsideItsSlotsAndRestoresAHalfFilledWindow) {
  OptionConfusion c(2);
  const float q[] = {0.5f, 0.5f, 0.0f};
  EXPECT_THROW(c.add(2, q, 2), std::out_of_range);
  EXPECT_THROW(c.add(0, q, 3), std::out_of_range);

  OptionConfusion a(8), b(8);
  add_merged_pair(a);
  rollout::MethodState s;
  a.save(s);
  b.restore(s);
  EXPECT_EQ(a.take(3).matrix, b.take(3).matrix);
  OptionConfusion other(4);
  EXPECT_THROW(other.restore(s), std::invalid_argument);
}

TEST(MergedOptionRuleTest, MovesTheWorseDecodedOptionOfAPairConfusedForEnoughReportsInARow) {
  MergedOptionRule rule(32, 0.5, 3);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(4, 0.4)), -1) << "a report under the threshold breaks the streak";
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), 1) << "third in a row; C_11 < C_00";
  rule.forget(1);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1) << "the moved option's pairs start over";
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(7, 0.9)), -1) << "a new K starts every streak over";
  EXPECT_EQ(rule.after_report(report_with(7, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(7, 0.9)), 1);

  MergedOptionRule off(32, 0.0, 1);
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(off.after_report(report_with(4, 1.9)), -1);
}

TEST(MergedOptionRuleTest, AMovedOptionsPairsWaitOutTheCooldownBeforeTheyCount) {
  MergedOptionRule rule(32, 0.5, 2, 3);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1);
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), 1);
  rule.forget(1);
  for (int r = 0; r < 3; ++r) EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1) << "cooling, report " << r;
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), -1) << "the streak starts after the cooldown";
  EXPECT_EQ(rule.after_report(report_with(4, 0.9)), 1);
  rule.forget(1);
  MergedOptionRule restored(32, 0.5, 2, 3);
  rollout::MethodState s;
  rule.save(s);
  restored.restore(s);
  for (int r = 0; r < 4; ++r) EXPECT_EQ(restored.after_report(report_with(4, 0.9)), -1) << "report " << r;
  EXPECT_EQ(restored.after_report(report_with(4, 0.9)), 1) << "the cooldown survives a checkpoint";
}

namespace {

// K 7: options 3-6 share one region and decode 0.1-0.3 each; no pair passes 0.5.
ConfusionReport four_way_merge() {
  ConfusionReport r;
  r.num_options = 7;
  r.matrix.assign(49, 0.0);
  for (int i = 0; i < 3; ++i) r.matrix[static_cast<size_t>(i) * 7 + i] = 0.9;
  const double diagonal[] = {0.3, 0.2, 0.1, 0.25};
  for (int i = 3; i < 7; ++i) {
    for (int j = 3; j < 7; ++j) r.matrix[static_cast<size_t>(i) * 7 + j] = i == j ? diagonal[i - 3] : 0.2;
  }
  return r;
}

}  // namespace

TEST(MergedOptionRuleTest, AnOptionDecodedUnderTheDiagonalThresholdMovesOneAtATime) {
  ConfusionReport merged = four_way_merge();
  ASSERT_LE(merged.at(3, 5) + merged.at(5, 3), 0.5);
  MergedOptionRule pairs_only(32, 0.5, 2);
  for (int r = 0; r < 4; ++r) EXPECT_EQ(pairs_only.after_report(merged), -1) << "no pair passes 0.5";

  MergedOptionRule rule(32, 0.5, 2, 0, 0.4);
  EXPECT_TRUE(rule.enabled());
  EXPECT_EQ(rule.after_report(merged), -1);
  EXPECT_EQ(rule.after_report(merged), 5) << "second report in a row: the lowest C_ii goes";
  rule.forget(5);
  EXPECT_EQ(rule.after_report(merged), -1) << "a move restarts every diagonal streak";
  EXPECT_EQ(rule.after_report(merged), 5);

  MergedOptionRule diagonal_only(32, 0.0, 1, 0, 0.4);
  EXPECT_TRUE(diagonal_only.enabled());
  EXPECT_EQ(diagonal_only.after_report(report_with(4, 1.9)), -1) << "the pair rule is off; C_ii >= 0.5";
  EXPECT_EQ(diagonal_only.after_report(merged), 5);

  MergedOptionRule restored(32, 0.5, 2, 0, 0.4);
  MergedOptionRule before(32, 0.5, 2, 0, 0.4);
  before.after_report(merged);
  rollout::MethodState s;
  before.save(s);
  restored.restore(s);
  EXPECT_EQ(restored.after_report(merged), 5) << "the diagonal streaks survive a checkpoint";
}

TEST(MergedOptionRuleTest, RestoredRuleKeepsItsStreaks) {
  MergedOptionRule a(32, 0.5, 3), b(32, 0.5, 3);
  a.after_report(report_with(4, 0.9));
  a.after_report(report_with(4, 0.9));
  rollout::MethodState s;
  a.save(s);
  b.restore(s);
  EXPECT_EQ(b.after_report(report_with(4, 0.9)), 1);
}
