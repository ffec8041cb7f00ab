// The heatmap tool's --expect ranges: parsing and the verdict line.
#include "tools/heatmap/expectations.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace irvic::heatmap;

TEST(ExpectationsTest, ParsesLowerAndUpperBounds) {
  const Expectation k = parse_expectation("K>=8");
  EXPECT_EQ(k.name, "K");
  EXPECT_TRUE(k.at_least);
  EXPECT_DOUBLE_EQ(k.bound, 8.0);
  const Expectation r = parse_expectation("doorway_ratio_exact<=1.5");
  EXPECT_EQ(r.name, "doorway_ratio_exact");
  EXPECT_FALSE(r.at_least);
  EXPECT_DOUBLE_EQ(r.bound, 1.5);
}

TEST(ExpectationsTest, RejectsUnknownFiguresMissingOperatorsAndNonNumbers) {
  EXPECT_THROW(parse_expectation("options>=8"), std::invalid_argument);
  EXPECT_THROW(parse_expectation("K=8"), std::invalid_argument);
  EXPECT_THROW(parse_expectation("K>=eight"), std::invalid_argument);
  EXPECT_THROW(parse_expectation("K>=8x"), std::invalid_argument);
  EXPECT_THROW(parse_expectation("K>="), std::invalid_argument);
  try {
    parse_expectation("options>=8");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("doorway_percentile"), std::string::npos) << "names what is accepted";
  }
}

TEST(ExpectationsTest, VerdictNamesEveryFigureOutsideItsRange) {
  const std::vector<Expectation> expected{parse_expectation("K>=8"), parse_expectation("empowerment>=1.5"),
                                          parse_expectation("doorway_ratio>=2")};
  const ExpectationVerdict in = check_expectations(expected, {{"K", 11}, {"empowerment", 1.7}, {"doorway_ratio", 2.4}});
  EXPECT_TRUE(in.met);
  EXPECT_EQ(in.line, "in the expected range (K 11 >= 8, empowerment 1.7 >= 1.5, doorway_ratio 2.4 >= 2)");
  const ExpectationVerdict out =
      check_expectations(expected, {{"K", 7}, {"empowerment", 1.6}, {"doorway_ratio", 1.36}});
  EXPECT_FALSE(out.met);
  EXPECT_EQ(out.line, "outside the expected range: K 7 < 8, doorway_ratio 1.36 < 2 (empowerment 1.6 >= 1.5)");
}

TEST(ExpectationsTest, AMissingOrNonFiniteFigureIsOutside) {
  const std::vector<Expectation> expected{parse_expectation("doorway_ratio>=2")};
  EXPECT_FALSE(check_expectations(expected, {}).met);
  EXPECT_FALSE(check_expectations(expected, {{"doorway_ratio", NAN}}).met);
  EXPECT_EQ(check_expectations(expected, {{"doorway_ratio", NAN}}).line,
            "outside the expected range: doorway_ratio n/a < 2");
}
